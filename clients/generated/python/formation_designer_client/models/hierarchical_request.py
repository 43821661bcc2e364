from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.hierarchical_request_encoding import HierarchicalRequestEncoding
from ..models.hierarchical_request_leaders import HierarchicalRequestLeaders
from ..models.hierarchical_request_local import HierarchicalRequestLocal
from ..models.hierarchical_request_output import HierarchicalRequestOutput
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.diagonal_agents import DiagonalAgents
  from ..models.simulate_options import SimulateOptions
  from ..models.team_agents import TeamAgents





T = TypeVar("T", bound="HierarchicalRequest")



@_attrs_define
class HierarchicalRequest:
    """ Groups with leaders: each group converges to its local shape, leaders to theirs.

        Attributes:
            agents (DiagonalAgents | TeamAgents): Decoupled agents {kind: diagonal, a, b} (every b nonzero), or the team
                form {kind: team, models, count | kinds} (docs/teams.md): one tree of trees, local and leaders 'star' or 'line'.
            formation (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im},
                or the binary form.
            encoding (HierarchicalRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re,
                im}. `base64`: arrays in the binary form {dtype, shape, base64}. Default: HierarchicalRequestEncoding.JSON.
            group_size (int | None | Unset): Instead of groups: consecutive groups of at most this size.
            groups (list[list[int]] | None | Unset): The partition into groups (0-based); each group's first member is its
                leader. Default: about √n balanced consecutive groups.
            leaders (HierarchicalRequestLeaders | Unset): The leader level's topology (designed for zero drift, Erratum 1).
                Default: HierarchicalRequestLeaders.STAR.
            local (HierarchicalRequestLocal | Unset): Each group's topology, rooted at its leader. Default:
                HierarchicalRequestLocal.STAR.
            local_margin (float | None | Unset): Groups' rate; default twice margin.
            margin (float | Unset): Convergence rate of the leader level. Default: 1.0.
            output (HierarchicalRequestOutput | Unset): Matrix form of the answer: `auto` (dense for dense designs, coo for
                structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo). Default:
                HierarchicalRequestOutput.AUTO.
            render (Literal['svg'] | None | Unset): `svg` adds `svg.graph` (and `svg.trajectory` with `simulate`) to the
                answer: pictures drawn by designer.plot.
            simulate (None | SimulateOptions | Unset): Also simulate the design and return `trajectory`.
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
     """

    agents: DiagonalAgents | TeamAgents
    formation: BinaryVector | ComplexVectorInput | list[float]
    encoding: HierarchicalRequestEncoding | Unset = HierarchicalRequestEncoding.JSON
    group_size: int | None | Unset = UNSET
    groups: list[list[int]] | None | Unset = UNSET
    leaders: HierarchicalRequestLeaders | Unset = HierarchicalRequestLeaders.STAR
    local: HierarchicalRequestLocal | Unset = HierarchicalRequestLocal.STAR
    local_margin: float | None | Unset = UNSET
    margin: float | Unset = 1.0
    output: HierarchicalRequestOutput | Unset = HierarchicalRequestOutput.AUTO
    render: Literal['svg'] | None | Unset = UNSET
    simulate: None | SimulateOptions | Unset = UNSET
    tol: float | Unset = 1e-09





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
        from ..models.team_agents import TeamAgents # noqa: PLC0415
        agents: dict[str, Any]
        if isinstance(self.agents, DiagonalAgents):
            agents = self.agents.to_dict()
        else:
            agents = self.agents.to_dict()


        formation: dict[str, Any] | list[float]
        if isinstance(self.formation, list):
            formation = self.formation


        elif isinstance(self.formation, ComplexVectorInput):
            formation = self.formation.to_dict()
        else:
            formation = self.formation.to_dict()


        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        group_size: int | None | Unset
        if isinstance(self.group_size, Unset):
            group_size = UNSET
        else:
            group_size = self.group_size

        groups: list[list[int]] | None | Unset
        if isinstance(self.groups, Unset):
            groups = UNSET
        elif isinstance(self.groups, list):
            groups = []
            for groups_type_0_item_data in self.groups:
                groups_type_0_item = groups_type_0_item_data


                groups.append(groups_type_0_item)


        else:
            groups = self.groups

        leaders: str | Unset = UNSET
        if not isinstance(self.leaders, Unset):
            leaders = self.leaders.value


        local: str | Unset = UNSET
        if not isinstance(self.local, Unset):
            local = self.local.value


        local_margin: float | None | Unset
        if isinstance(self.local_margin, Unset):
            local_margin = UNSET
        else:
            local_margin = self.local_margin

        margin = self.margin

        output: str | Unset = UNSET
        if not isinstance(self.output, Unset):
            output = self.output.value


        render: Literal['svg'] | None | Unset
        if isinstance(self.render, Unset):
            render = UNSET
        else:
            render = self.render

        simulate: dict[str, Any] | None | Unset
        if isinstance(self.simulate, Unset):
            simulate = UNSET
        elif isinstance(self.simulate, SimulateOptions):
            simulate = self.simulate.to_dict()
        else:
            simulate = self.simulate

        tol = self.tol


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "agents": agents,
            "formation": formation,
        })
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if group_size is not UNSET:
            field_dict["group_size"] = group_size
        if groups is not UNSET:
            field_dict["groups"] = groups
        if leaders is not UNSET:
            field_dict["leaders"] = leaders
        if local is not UNSET:
            field_dict["local"] = local
        if local_margin is not UNSET:
            field_dict["local_margin"] = local_margin
        if margin is not UNSET:
            field_dict["margin"] = margin
        if output is not UNSET:
            field_dict["output"] = output
        if render is not UNSET:
            field_dict["render"] = render
        if simulate is not UNSET:
            field_dict["simulate"] = simulate
        if tol is not UNSET:
            field_dict["tol"] = tol

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
        from ..models.team_agents import TeamAgents # noqa: PLC0415
        d = dict(src_dict)
        def _parse_agents(data: object) -> DiagonalAgents | TeamAgents:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                agents_type_0 = DiagonalAgents.from_dict(data)



                return agents_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            agents_type_1 = TeamAgents.from_dict(data)



            return agents_type_1

        agents = _parse_agents(d.pop("agents"))


        def _parse_formation(data: object) -> BinaryVector | ComplexVectorInput | list[float]:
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

        formation = _parse_formation(d.pop("formation"))


        _encoding = d.pop("encoding", UNSET)
        encoding: HierarchicalRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = HierarchicalRequestEncoding(_encoding)




        def _parse_group_size(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        group_size = _parse_group_size(d.pop("group_size", UNSET))


        def _parse_groups(data: object) -> list[list[int]] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                groups_type_0 = []
                _groups_type_0 = data
                for groups_type_0_item_data in (_groups_type_0):
                    groups_type_0_item = cast(list[int], groups_type_0_item_data)

                    groups_type_0.append(groups_type_0_item)

                return groups_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[list[int]] | None | Unset, data)

        groups = _parse_groups(d.pop("groups", UNSET))


        _leaders = d.pop("leaders", UNSET)
        leaders: HierarchicalRequestLeaders | Unset
        if isinstance(_leaders,  Unset):
            leaders = UNSET
        else:
            leaders = HierarchicalRequestLeaders(_leaders)




        _local = d.pop("local", UNSET)
        local: HierarchicalRequestLocal | Unset
        if isinstance(_local,  Unset):
            local = UNSET
        else:
            local = HierarchicalRequestLocal(_local)




        def _parse_local_margin(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        local_margin = _parse_local_margin(d.pop("local_margin", UNSET))


        margin = d.pop("margin", UNSET)

        _output = d.pop("output", UNSET)
        output: HierarchicalRequestOutput | Unset
        if isinstance(_output,  Unset):
            output = UNSET
        else:
            output = HierarchicalRequestOutput(_output)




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


        def _parse_simulate(data: object) -> None | SimulateOptions | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                simulate_type_0 = SimulateOptions.from_dict(data)



                return simulate_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SimulateOptions | Unset, data)

        simulate = _parse_simulate(d.pop("simulate", UNSET))


        tol = d.pop("tol", UNSET)

        hierarchical_request = cls(
            agents=agents,
            formation=formation,
            encoding=encoding,
            group_size=group_size,
            groups=groups,
            leaders=leaders,
            local=local,
            local_margin=local_margin,
            margin=margin,
            output=output,
            render=render,
            simulate=simulate,
            tol=tol,
        )

        return hierarchical_request

