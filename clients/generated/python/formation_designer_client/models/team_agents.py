from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.double_integrator_model import DoubleIntegratorModel
  from ..models.first_order_model import FirstOrderModel
  from ..models.integrator_chain_model import IntegratorChainModel
  from ..models.matrices_model import MatricesModel





T = TypeVar("T", bound="TeamAgents")



@_attrs_define
class TeamAgents:
    """ Agents with their own dynamics: distinct models, and which one each agent is.

        Attributes:
            kind (Literal['team']): Always `team` (may be left out: {models, …} says it).
            models (list[DoubleIntegratorModel | FirstOrderModel | IntegratorChainModel | MatricesModel]): The distinct
                agent models.
            count (int | None | Unset): A homogeneous team: this many agents, all of models[0].
            kinds (list[int] | None | Unset): kinds[i]: the index in models of agent i's model.
     """

    kind: Literal['team']
    models: list[DoubleIntegratorModel | FirstOrderModel | IntegratorChainModel | MatricesModel]
    count: int | None | Unset = UNSET
    kinds: list[int] | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.double_integrator_model import DoubleIntegratorModel # noqa: PLC0415
        from ..models.first_order_model import FirstOrderModel # noqa: PLC0415
        from ..models.integrator_chain_model import IntegratorChainModel # noqa: PLC0415
        from ..models.matrices_model import MatricesModel # noqa: PLC0415
        kind = self.kind

        models = []
        for models_item_data in self.models:
            models_item: dict[str, Any]
            if isinstance(models_item_data, FirstOrderModel):
                models_item = models_item_data.to_dict()
            elif isinstance(models_item_data, DoubleIntegratorModel):
                models_item = models_item_data.to_dict()
            elif isinstance(models_item_data, IntegratorChainModel):
                models_item = models_item_data.to_dict()
            else:
                models_item = models_item_data.to_dict()

            models.append(models_item)



        count: int | None | Unset
        if isinstance(self.count, Unset):
            count = UNSET
        else:
            count = self.count

        kinds: list[int] | None | Unset
        if isinstance(self.kinds, Unset):
            kinds = UNSET
        elif isinstance(self.kinds, list):
            kinds = self.kinds


        else:
            kinds = self.kinds


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "kind": kind,
            "models": models,
        })
        if count is not UNSET:
            field_dict["count"] = count
        if kinds is not UNSET:
            field_dict["kinds"] = kinds

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.double_integrator_model import DoubleIntegratorModel # noqa: PLC0415
        from ..models.first_order_model import FirstOrderModel # noqa: PLC0415
        from ..models.integrator_chain_model import IntegratorChainModel # noqa: PLC0415
        from ..models.matrices_model import MatricesModel # noqa: PLC0415
        d = dict(src_dict)
        kind = cast(Literal['team'] , d.pop("kind"))
        if kind != 'team':
            raise ValueError(f"kind must match const 'team', got '{kind}'")

        models = []
        _models = d.pop("models")
        for models_item_data in (_models):
            def _parse_models_item(data: object) -> DoubleIntegratorModel | FirstOrderModel | IntegratorChainModel | MatricesModel:
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    models_item_type_0 = FirstOrderModel.from_dict(data)



                    return models_item_type_0
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    models_item_type_1 = DoubleIntegratorModel.from_dict(data)



                    return models_item_type_1
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    models_item_type_2 = IntegratorChainModel.from_dict(data)



                    return models_item_type_2
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                if not isinstance(data, dict):
                    raise TypeError()
                models_item_type_3 = MatricesModel.from_dict(data)



                return models_item_type_3

            models_item = _parse_models_item(models_item_data)

            models.append(models_item)


        def _parse_count(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        count = _parse_count(d.pop("count", UNSET))


        def _parse_kinds(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                kinds_type_0 = cast(list[int], data)

                return kinds_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        kinds = _parse_kinds(d.pop("kinds", UNSET))


        team_agents = cls(
            kind=kind,
            models=models,
            count=count,
            kinds=kinds,
        )

        return team_agents

