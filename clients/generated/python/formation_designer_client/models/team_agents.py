from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.team_model import TeamModel





T = TypeVar("T", bound="TeamAgents")



@_attrs_define
class TeamAgents:
    """ Agents with their own dynamics: distinct models, and which one each agent is.

        Attributes:
            models (list[TeamModel]): The distinct agent models.
            count (int | None | Unset): A homogeneous team: this many agents, all of models[0].
            kinds (list[int] | None | Unset): kinds[i]: the index in models of agent i's model.
     """

    models: list[TeamModel]
    count: int | None | Unset = UNSET
    kinds: list[int] | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.team_model import TeamModel # noqa: PLC0415
        models = []
        for models_item_data in self.models:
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
            "models": models,
        })
        if count is not UNSET:
            field_dict["count"] = count
        if kinds is not UNSET:
            field_dict["kinds"] = kinds

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.team_model import TeamModel # noqa: PLC0415
        d = dict(src_dict)
        models = []
        _models = d.pop("models")
        for models_item_data in (_models):
            models_item = TeamModel.from_dict(models_item_data)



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
            models=models,
            count=count,
            kinds=kinds,
        )

        return team_agents

