from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.example_out_body import ExampleOutBody





T = TypeVar("T", bound="ExampleOut")



@_attrs_define
class ExampleOut:
    """ A ready-to-send request body taken from the paper.

        Attributes:
            body (ExampleOutBody): The request body, in the wire format.
            description (str): Which example of the paper, and what it shows.
            endpoint (str): Path to POST the body to, e.g. /v1/assign.
            name (str): Short name, used in /v1/examples/{name}.
     """

    body: ExampleOutBody
    description: str
    endpoint: str
    name: str





    def to_dict(self) -> dict[str, Any]:
        from ..models.example_out_body import ExampleOutBody # noqa: PLC0415
        body = self.body.to_dict()

        description = self.description

        endpoint = self.endpoint

        name = self.name


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "body": body,
            "description": description,
            "endpoint": endpoint,
            "name": name,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.example_out_body import ExampleOutBody # noqa: PLC0415
        d = dict(src_dict)
        body = ExampleOutBody.from_dict(d.pop("body"))




        description = d.pop("description")

        endpoint = d.pop("endpoint")

        name = d.pop("name")

        example_out = cls(
            body=body,
            description=description,
            endpoint=endpoint,
            name=name,
        )

        return example_out

