from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.formation_request import FormationRequest





T = TypeVar("T", bound="FormationReplay")



@_attrs_define
class FormationReplay:
    """ A design made by ``POST /v1/formations``, given by its request.

        Attributes:
            body (FormationRequest): Problem 1: drive the agents to c·f for any initial state (Proposition 1).
            endpoint (Literal['/v1/formations']): The design endpoint the body is for.
     """

    body: FormationRequest
    endpoint: Literal['/v1/formations']





    def to_dict(self) -> dict[str, Any]:
        from ..models.formation_request import FormationRequest # noqa: PLC0415
        body = self.body.to_dict()

        endpoint = self.endpoint


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "body": body,
            "endpoint": endpoint,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.formation_request import FormationRequest # noqa: PLC0415
        d = dict(src_dict)
        body = FormationRequest.from_dict(d.pop("body"))




        endpoint = cast(Literal['/v1/formations'] , d.pop("endpoint"))
        if endpoint != '/v1/formations':
            raise ValueError(f"endpoint must match const '/v1/formations', got '{endpoint}'")

        formation_replay = cls(
            body=body,
            endpoint=endpoint,
        )

        return formation_replay

