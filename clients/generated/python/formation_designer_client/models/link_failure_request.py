from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.design_request_ref import DesignRequestRef





T = TypeVar("T", bound="LinkFailureRequest")



@_attrs_define
class LinkFailureRequest:
    """ A Problem 1 design (the request that makes it) and which failure sets to study.

        Attributes:
            design (DesignRequestRef): A design request, as it would be posted to its endpoint.
            k (int | Unset): Largest number of links failing together. Default: 1.
            sample (int | None | Unset): Study this many random failure sets (uniform over all sets of up to k links)
                instead of every one; needed above FORMATION_MAX_STUDY_SETS.
            seed (int | Unset): Seed of the sample. Default: 0.
            worst (int | Unset): How many worst cases to list. Default: 10.
     """

    design: DesignRequestRef
    k: int | Unset = 1
    sample: int | None | Unset = UNSET
    seed: int | Unset = 0
    worst: int | Unset = 10





    def to_dict(self) -> dict[str, Any]:
        from ..models.design_request_ref import DesignRequestRef # noqa: PLC0415
        design = self.design.to_dict()

        k = self.k

        sample: int | None | Unset
        if isinstance(self.sample, Unset):
            sample = UNSET
        else:
            sample = self.sample

        seed = self.seed

        worst = self.worst


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "design": design,
        })
        if k is not UNSET:
            field_dict["k"] = k
        if sample is not UNSET:
            field_dict["sample"] = sample
        if seed is not UNSET:
            field_dict["seed"] = seed
        if worst is not UNSET:
            field_dict["worst"] = worst

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.design_request_ref import DesignRequestRef # noqa: PLC0415
        d = dict(src_dict)
        design = DesignRequestRef.from_dict(d.pop("design"))




        k = d.pop("k", UNSET)

        def _parse_sample(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        sample = _parse_sample(d.pop("sample", UNSET))


        seed = d.pop("seed", UNSET)

        worst = d.pop("worst", UNSET)

        link_failure_request = cls(
            design=design,
            k=k,
            sample=sample,
            seed=seed,
            worst=worst,
        )

        return link_failure_request

