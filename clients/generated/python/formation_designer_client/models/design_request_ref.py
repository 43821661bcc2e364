from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.design_request_ref_endpoint import DesignRequestRefEndpoint
from typing import cast

if TYPE_CHECKING:
  from ..models.design_request_ref_body import DesignRequestRefBody





T = TypeVar("T", bound="DesignRequestRef")



@_attrs_define
class DesignRequestRef:
    """ A design request, as it would be posted to its endpoint.

        Attributes:
            body (DesignRequestRefBody): Its request body (validated by that endpoint's schema; its own simulate and render
                are ignored).
            endpoint (DesignRequestRefEndpoint): The design endpoint the body is for.
     """

    body: DesignRequestRefBody
    endpoint: DesignRequestRefEndpoint





    def to_dict(self) -> dict[str, Any]:
        from ..models.design_request_ref_body import DesignRequestRefBody # noqa: PLC0415
        body = self.body.to_dict()

        endpoint = self.endpoint.value


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "body": body,
            "endpoint": endpoint,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.design_request_ref_body import DesignRequestRefBody # noqa: PLC0415
        d = dict(src_dict)
        body = DesignRequestRefBody.from_dict(d.pop("body"))




        endpoint = DesignRequestRefEndpoint(d.pop("endpoint"))




        design_request_ref = cls(
            body=body,
            endpoint=endpoint,
        )

        return design_request_ref

