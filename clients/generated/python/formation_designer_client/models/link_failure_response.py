from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.failure_case import FailureCase
  from ..models.link_failure_response_nominal import LinkFailureResponseNominal
  from ..models.link_failure_response_summary import LinkFailureResponseSummary





T = TypeVar("T", bound="LinkFailureResponse")



@_attrs_define
class LinkFailureResponse:
    """ Summary statistics and the worst cases of a link-failure study.

        Attributes:
            agents (int): Number of agents.
            links (int): Links of the design (each can fail).
            nominal (LinkFailureResponseNominal): The design without failures (status, distance, margin, residual).
            notes (list[str]): What the reader should know.
            sampled (bool): Whether the sets are a random sample.
            sets (int): Failure sets studied.
            summary (LinkFailureResponseSummary): counts per status, converging_fraction, distance (max, median, mean) and
                margin (min, median) over the converging sets, and the same by set size (by_size).
            total_sets (int): Failure sets of up to k links there are.
            worst (list[FailureCase]): The worst sets: not converging first, then farthest, then slowest.
     """

    agents: int
    links: int
    nominal: LinkFailureResponseNominal
    notes: list[str]
    sampled: bool
    sets: int
    summary: LinkFailureResponseSummary
    total_sets: int
    worst: list[FailureCase]





    def to_dict(self) -> dict[str, Any]:
        from ..models.failure_case import FailureCase # noqa: PLC0415
        from ..models.link_failure_response_nominal import LinkFailureResponseNominal # noqa: PLC0415
        from ..models.link_failure_response_summary import LinkFailureResponseSummary # noqa: PLC0415
        agents = self.agents

        links = self.links

        nominal = self.nominal.to_dict()

        notes = self.notes



        sampled = self.sampled

        sets = self.sets

        summary = self.summary.to_dict()

        total_sets = self.total_sets

        worst = []
        for worst_item_data in self.worst:
            worst_item = worst_item_data.to_dict()
            worst.append(worst_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "agents": agents,
            "links": links,
            "nominal": nominal,
            "notes": notes,
            "sampled": sampled,
            "sets": sets,
            "summary": summary,
            "total_sets": total_sets,
            "worst": worst,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.failure_case import FailureCase # noqa: PLC0415
        from ..models.link_failure_response_nominal import LinkFailureResponseNominal # noqa: PLC0415
        from ..models.link_failure_response_summary import LinkFailureResponseSummary # noqa: PLC0415
        d = dict(src_dict)
        agents = d.pop("agents")

        links = d.pop("links")

        nominal = LinkFailureResponseNominal.from_dict(d.pop("nominal"))




        notes = cast(list[str], d.pop("notes"))


        sampled = d.pop("sampled")

        sets = d.pop("sets")

        summary = LinkFailureResponseSummary.from_dict(d.pop("summary"))




        total_sets = d.pop("total_sets")

        worst = []
        _worst = d.pop("worst")
        for worst_item_data in (_worst):
            worst_item = FailureCase.from_dict(worst_item_data)



            worst.append(worst_item)


        link_failure_response = cls(
            agents=agents,
            links=links,
            nominal=nominal,
            notes=notes,
            sampled=sampled,
            sets=sets,
            summary=summary,
            total_sets=total_sets,
            worst=worst,
        )

        return link_failure_response

