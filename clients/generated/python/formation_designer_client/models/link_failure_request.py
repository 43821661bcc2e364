from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.assign_replay import AssignReplay
  from ..models.circular_replay import CircularReplay
  from ..models.formation_replay import FormationReplay
  from ..models.hierarchical_replay import HierarchicalReplay
  from ..models.rigid_replay import RigidReplay
  from ..models.topology_design_replay import TopologyDesignReplay





T = TypeVar("T", bound="LinkFailureRequest")



@_attrs_define
class LinkFailureRequest:
    """ A Problem 1 design (the request that makes it) and which failure sets to study.

        Attributes:
            design (AssignReplay | CircularReplay | FormationReplay | HierarchicalReplay | None | RigidReplay |
                TopologyDesignReplay | Unset): The request that makes the design (a Problem 1 design: /v1/formations,
                /v1/hierarchical, /v1/assign of a formation, …), or give `design_id`.
            design_id (None | str | Unset): Id of a kept design (an answer kept with `?keep=true`, or a succeeded job's id)
                instead of `design`: its request is made again (docs/jobs.md).
            k (int | Unset): Largest number of links failing together. Default: 1.
            sample (int | None | Unset): Study this many random failure sets (uniform over all sets of up to k links)
                instead of every one; needed above FORMATION_MAX_STUDY_SETS.
            seed (int | Unset): Seed of the sample. Default: 0.
            worst (int | Unset): How many worst cases to list. Default: 10.
     """

    design: AssignReplay | CircularReplay | FormationReplay | HierarchicalReplay | None | RigidReplay | TopologyDesignReplay | Unset = UNSET
    design_id: None | str | Unset = UNSET
    k: int | Unset = 1
    sample: int | None | Unset = UNSET
    seed: int | Unset = 0
    worst: int | Unset = 10





    def to_dict(self) -> dict[str, Any]:
        from ..models.assign_replay import AssignReplay # noqa: PLC0415
        from ..models.circular_replay import CircularReplay # noqa: PLC0415
        from ..models.formation_replay import FormationReplay # noqa: PLC0415
        from ..models.hierarchical_replay import HierarchicalReplay # noqa: PLC0415
        from ..models.rigid_replay import RigidReplay # noqa: PLC0415
        from ..models.topology_design_replay import TopologyDesignReplay # noqa: PLC0415
        design: dict[str, Any] | None | Unset
        if isinstance(self.design, Unset):
            design = UNSET
        elif isinstance(self.design, AssignReplay):
            design = self.design.to_dict()
        elif isinstance(self.design, FormationReplay):
            design = self.design.to_dict()
        elif isinstance(self.design, RigidReplay):
            design = self.design.to_dict()
        elif isinstance(self.design, CircularReplay):
            design = self.design.to_dict()
        elif isinstance(self.design, HierarchicalReplay):
            design = self.design.to_dict()
        elif isinstance(self.design, TopologyDesignReplay):
            design = self.design.to_dict()
        else:
            design = self.design

        design_id: None | str | Unset
        if isinstance(self.design_id, Unset):
            design_id = UNSET
        else:
            design_id = self.design_id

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
        })
        if design is not UNSET:
            field_dict["design"] = design
        if design_id is not UNSET:
            field_dict["design_id"] = design_id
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
        from ..models.assign_replay import AssignReplay # noqa: PLC0415
        from ..models.circular_replay import CircularReplay # noqa: PLC0415
        from ..models.formation_replay import FormationReplay # noqa: PLC0415
        from ..models.hierarchical_replay import HierarchicalReplay # noqa: PLC0415
        from ..models.rigid_replay import RigidReplay # noqa: PLC0415
        from ..models.topology_design_replay import TopologyDesignReplay # noqa: PLC0415
        d = dict(src_dict)
        def _parse_design(data: object) -> AssignReplay | CircularReplay | FormationReplay | HierarchicalReplay | None | RigidReplay | TopologyDesignReplay | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                design_type_0_type_0 = AssignReplay.from_dict(data)



                return design_type_0_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                design_type_0_type_1 = FormationReplay.from_dict(data)



                return design_type_0_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                design_type_0_type_2 = RigidReplay.from_dict(data)



                return design_type_0_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                design_type_0_type_3 = CircularReplay.from_dict(data)



                return design_type_0_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                design_type_0_type_4 = HierarchicalReplay.from_dict(data)



                return design_type_0_type_4
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                design_type_0_type_5 = TopologyDesignReplay.from_dict(data)



                return design_type_0_type_5
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AssignReplay | CircularReplay | FormationReplay | HierarchicalReplay | None | RigidReplay | TopologyDesignReplay | Unset, data)

        design = _parse_design(d.pop("design", UNSET))


        def _parse_design_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        design_id = _parse_design_id(d.pop("design_id", UNSET))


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
            design_id=design_id,
            k=k,
            sample=sample,
            seed=seed,
            worst=worst,
        )

        return link_failure_request

