from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.simulate_request_encoding import SimulateRequestEncoding
from ..models.simulate_request_method import SimulateRequestMethod
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.assign_replay import AssignReplay
  from ..models.binary_vector import BinaryVector
  from ..models.circular_replay import CircularReplay
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.formation_replay import FormationReplay
  from ..models.hierarchical_replay import HierarchicalReplay
  from ..models.rigid_replay import RigidReplay
  from ..models.topology_design_replay import TopologyDesignReplay





T = TypeVar("T", bound="SimulateRequest")



@_attrs_define
class SimulateRequest:
    """ A design (given by the request that makes it), an initial state and a time grid.

    Simulation uses what the designer knows about the design — its
    eigenstructure or closed form — so the design is recomputed from its
    request rather than taken as a bare gain (a design is cheap next to a
    trustworthy trajectory of a non-normal closed loop).

        Attributes:
            t_final (float): Final time (the grid starts at 0).
            x0 (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im}, or the
                binary form.
            design (AssignReplay | CircularReplay | FormationReplay | HierarchicalReplay | None | RigidReplay |
                TopologyDesignReplay | Unset): The request that makes the design (or give `design_id`).
            design_id (None | str | Unset): Id of a kept design (an answer kept with `?keep=true`, or a succeeded job's id)
                instead of `design`: its request is made again (docs/jobs.md).
            encoding (SimulateRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re, im}.
                `base64`: arrays in the binary form {dtype, shape, base64}. Default: SimulateRequestEncoding.JSON.
            method (SimulateRequestMethod | Unset): How to compute the states: `auto` picks the exact closed form or modal
                solution, expm_multiply for sparse loops, an ODE solver for a rigid formation (`ode` is for /v1/formations/rigid
                designs only). Default: SimulateRequestMethod.AUTO.
            render (Literal['svg'] | None | Unset): `svg` adds `svg.graph` (and `svg.trajectory` with `simulate`) to the
                answer: pictures drawn by designer.plot.
            samples (int | Unset): Number of sample times, end points included. At most the server's FORMATION_MAX_SAMPLES
                (default 10000), and samples × agents at most FORMATION_MAX_TRAJECTORY_VALUES (default 5000000): above either, a
                422 `limit_exceeded` before anything is designed. The limits are settings of the deployment, so the schema
                states no maximum. Default: 201.
     """

    t_final: float
    x0: BinaryVector | ComplexVectorInput | list[float]
    design: AssignReplay | CircularReplay | FormationReplay | HierarchicalReplay | None | RigidReplay | TopologyDesignReplay | Unset = UNSET
    design_id: None | str | Unset = UNSET
    encoding: SimulateRequestEncoding | Unset = SimulateRequestEncoding.JSON
    method: SimulateRequestMethod | Unset = SimulateRequestMethod.AUTO
    render: Literal['svg'] | None | Unset = UNSET
    samples: int | Unset = 201





    def to_dict(self) -> dict[str, Any]:
        from ..models.assign_replay import AssignReplay # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.circular_replay import CircularReplay # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.formation_replay import FormationReplay # noqa: PLC0415
        from ..models.hierarchical_replay import HierarchicalReplay # noqa: PLC0415
        from ..models.rigid_replay import RigidReplay # noqa: PLC0415
        from ..models.topology_design_replay import TopologyDesignReplay # noqa: PLC0415
        t_final = self.t_final

        x0: dict[str, Any] | list[float]
        if isinstance(self.x0, list):
            x0 = self.x0


        elif isinstance(self.x0, ComplexVectorInput):
            x0 = self.x0.to_dict()
        else:
            x0 = self.x0.to_dict()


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

        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method.value


        render: Literal['svg'] | None | Unset
        if isinstance(self.render, Unset):
            render = UNSET
        else:
            render = self.render

        samples = self.samples


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "t_final": t_final,
            "x0": x0,
        })
        if design is not UNSET:
            field_dict["design"] = design
        if design_id is not UNSET:
            field_dict["design_id"] = design_id
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if method is not UNSET:
            field_dict["method"] = method
        if render is not UNSET:
            field_dict["render"] = render
        if samples is not UNSET:
            field_dict["samples"] = samples

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.assign_replay import AssignReplay # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.circular_replay import CircularReplay # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.formation_replay import FormationReplay # noqa: PLC0415
        from ..models.hierarchical_replay import HierarchicalReplay # noqa: PLC0415
        from ..models.rigid_replay import RigidReplay # noqa: PLC0415
        from ..models.topology_design_replay import TopologyDesignReplay # noqa: PLC0415
        d = dict(src_dict)
        t_final = d.pop("t_final")

        def _parse_x0(data: object) -> BinaryVector | ComplexVectorInput | list[float]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_vector_input_type_0 = cast(list[float], data)

                return componentsschemas_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_1 = ComplexVectorInput.from_dict(data)



                return componentsschemas_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_vector_input_type_2 = BinaryVector.from_dict(data)



            return componentsschemas_vector_input_type_2

        x0 = _parse_x0(d.pop("x0"))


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


        _encoding = d.pop("encoding", UNSET)
        encoding: SimulateRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = SimulateRequestEncoding(_encoding)




        _method = d.pop("method", UNSET)
        method: SimulateRequestMethod | Unset
        if isinstance(_method,  Unset):
            method = UNSET
        else:
            method = SimulateRequestMethod(_method)




        def _parse_render(data: object) -> Literal['svg'] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            render_type_0 = cast(Literal['svg'] , data)
            if render_type_0 != 'svg':
                raise ValueError(f"render_type_0 must match const 'svg', got '{render_type_0}'")
            return render_type_0
            return cast(Literal['svg'] | None | Unset, data)

        render = _parse_render(d.pop("render", UNSET))


        samples = d.pop("samples", UNSET)

        simulate_request = cls(
            t_final=t_final,
            x0=x0,
            design=design,
            design_id=design_id,
            encoding=encoding,
            method=method,
            render=render,
            samples=samples,
        )

        return simulate_request

