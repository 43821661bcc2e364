from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.kept_design_answer import KeptDesignAnswer
  from ..models.kept_design_request import KeptDesignRequest





T = TypeVar("T", bound="KeptDesign")



@_attrs_define
class KeptDesign:
    """ An answer kept with `?keep=true` (or a succeeded job's), with its request.

        Attributes:
            answer (KeptDesignAnswer): The endpoint's answer, as it was given (the same body).
            created_at (float): When it was kept, seconds since the Unix epoch.
            endpoint (str): The endpoint that answered.
            id (str): The id (`design_id` in /v1/simulate, /v1/repair, studies).
            request (KeptDesignRequest): The request body, as it was sent.
     """

    answer: KeptDesignAnswer
    created_at: float
    endpoint: str
    id: str
    request: KeptDesignRequest





    def to_dict(self) -> dict[str, Any]:
        from ..models.kept_design_answer import KeptDesignAnswer # noqa: PLC0415
        from ..models.kept_design_request import KeptDesignRequest # noqa: PLC0415
        answer = self.answer.to_dict()

        created_at = self.created_at

        endpoint = self.endpoint

        id = self.id

        request = self.request.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "answer": answer,
            "created_at": created_at,
            "endpoint": endpoint,
            "id": id,
            "request": request,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.kept_design_answer import KeptDesignAnswer # noqa: PLC0415
        from ..models.kept_design_request import KeptDesignRequest # noqa: PLC0415
        d = dict(src_dict)
        answer = KeptDesignAnswer.from_dict(d.pop("answer"))




        created_at = d.pop("created_at")

        endpoint = d.pop("endpoint")

        id = d.pop("id")

        request = KeptDesignRequest.from_dict(d.pop("request"))




        kept_design = cls(
            answer=answer,
            created_at=created_at,
            endpoint=endpoint,
            id=id,
            request=request,
        )

        return kept_design

