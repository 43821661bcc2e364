from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.topology_design_request_certificate import TopologyDesignRequestCertificate
from ..models.topology_design_request_encoding import TopologyDesignRequestEncoding
from ..models.topology_design_request_objective import TopologyDesignRequestObjective
from ..models.topology_design_request_output import TopologyDesignRequestOutput
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.diagonal_agents import DiagonalAgents
  from ..models.edge_ref import EdgeRef
  from ..models.matrix_agents import MatrixAgents
  from ..models.simulate_options import SimulateOptions





T = TypeVar("T", bound="TopologyDesignRequest")



@_attrs_define
class TopologyDesignRequest:
    """ Design a certified formation gain inside an allowed edge set (docs/theory.md §6).

        Attributes:
            agents (DiagonalAgents | MatrixAgents): The agents: ``{kind: diagonal, a, b}`` or ``{kind: matrix, A, B}`` (full
                matrices).
            formation (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im},
                or the binary form.
            allowed_edges (list[EdgeRef] | None | Unset): Edges the design may use (default: every pair).
            alpha (float | Unset): Decay rate to certify. Default: 0.5.
            certificate (TopologyDesignRequestCertificate | Unset): auto: sparse_gershgorin for scalar agents above 30, else
                gershgorin; sparse_gershgorin: scaled discs, one cone per allowed edge (O(edges + n), large teams); gershgorin:
                discs in the nominal eigen-coordinates (dense, small n); lyapunov: an LMI (tighter, small n); lyapunov_diagonal:
                a diagonal Lyapunov P kept scaled diagonally dominant, one cone per allowed pair, alternated with P over the
                rounds (O(edges + n), scalar agents). docs/convex.md. Default: TopologyDesignRequestCertificate.AUTO.
            encoding (TopologyDesignRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re,
                im}. `base64`: arrays in the binary form {dtype, shape, base64}. Default: TopologyDesignRequestEncoding.JSON.
            forbidden_edges (list[EdgeRef] | None | Unset): Edges removed from the allowed set.
            link_cost (list[float] | None | Unset): objective cost: one nonnegative cost per allowed edge, in the order of
                allowed_edges (default: the distance between the two agents' formation points).
            max_gain (float | None | Unset): objective margin: bound on ‖F‖_F (default the start's); links, cost: an
                optional bound.
            objective (TopologyDesignRequestObjective | Unset): gain: smallest ‖F‖ at rate alpha; margin: fastest with
                max_gain; links: fewest links at rate alpha (reweighted ℓ1, sparse certificate); cost: cheapest links at rate
                alpha, min Σ link_cost·|F| (sparse certificate). docs/convex.md. Default: TopologyDesignRequestObjective.GAIN.
            output (TopologyDesignRequestOutput | Unset): Matrix form of the answer: `auto` (dense for dense designs, coo
                for structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo). Default:
                TopologyDesignRequestOutput.AUTO.
            render (Literal['svg'] | None | Unset): `svg` adds `svg.graph` (and `svg.trajectory` with `simulate`) to the
                answer: pictures drawn by designer.plot.
            root (int | None | Unset): Preferred root of the start tree.
            rounds (int | Unset): Certificate re-centring rounds. Default: 1.
            simulate (None | SimulateOptions | Unset): Also simulate the design and return `trajectory`.
            time_limit (float | None | Unset): Seconds for each solve (at most the server's FORMATION_CONVEX_TIME_LIMIT, its
                default). A solver stopped by it is reported (extras.improved false, the status in the notes), never passed off
                as optimised.
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
     """

    agents: DiagonalAgents | MatrixAgents
    formation: BinaryVector | ComplexVectorInput | list[float]
    allowed_edges: list[EdgeRef] | None | Unset = UNSET
    alpha: float | Unset = 0.5
    certificate: TopologyDesignRequestCertificate | Unset = TopologyDesignRequestCertificate.AUTO
    encoding: TopologyDesignRequestEncoding | Unset = TopologyDesignRequestEncoding.JSON
    forbidden_edges: list[EdgeRef] | None | Unset = UNSET
    link_cost: list[float] | None | Unset = UNSET
    max_gain: float | None | Unset = UNSET
    objective: TopologyDesignRequestObjective | Unset = TopologyDesignRequestObjective.GAIN
    output: TopologyDesignRequestOutput | Unset = TopologyDesignRequestOutput.AUTO
    render: Literal['svg'] | None | Unset = UNSET
    root: int | None | Unset = UNSET
    rounds: int | Unset = 1
    simulate: None | SimulateOptions | Unset = UNSET
    time_limit: float | None | Unset = UNSET
    tol: float | Unset = 1e-09





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.edge_ref import EdgeRef # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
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


        allowed_edges: list[dict[str, Any]] | None | Unset
        if isinstance(self.allowed_edges, Unset):
            allowed_edges = UNSET
        elif isinstance(self.allowed_edges, list):
            allowed_edges = []
            for allowed_edges_type_0_item_data in self.allowed_edges:
                allowed_edges_type_0_item = allowed_edges_type_0_item_data.to_dict()
                allowed_edges.append(allowed_edges_type_0_item)


        else:
            allowed_edges = self.allowed_edges

        alpha = self.alpha

        certificate: str | Unset = UNSET
        if not isinstance(self.certificate, Unset):
            certificate = self.certificate.value


        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        forbidden_edges: list[dict[str, Any]] | None | Unset
        if isinstance(self.forbidden_edges, Unset):
            forbidden_edges = UNSET
        elif isinstance(self.forbidden_edges, list):
            forbidden_edges = []
            for forbidden_edges_type_0_item_data in self.forbidden_edges:
                forbidden_edges_type_0_item = forbidden_edges_type_0_item_data.to_dict()
                forbidden_edges.append(forbidden_edges_type_0_item)


        else:
            forbidden_edges = self.forbidden_edges

        link_cost: list[float] | None | Unset
        if isinstance(self.link_cost, Unset):
            link_cost = UNSET
        elif isinstance(self.link_cost, list):
            link_cost = self.link_cost


        else:
            link_cost = self.link_cost

        max_gain: float | None | Unset
        if isinstance(self.max_gain, Unset):
            max_gain = UNSET
        else:
            max_gain = self.max_gain

        objective: str | Unset = UNSET
        if not isinstance(self.objective, Unset):
            objective = self.objective.value


        output: str | Unset = UNSET
        if not isinstance(self.output, Unset):
            output = self.output.value


        render: Literal['svg'] | None | Unset
        if isinstance(self.render, Unset):
            render = UNSET
        else:
            render = self.render

        root: int | None | Unset
        if isinstance(self.root, Unset):
            root = UNSET
        else:
            root = self.root

        rounds = self.rounds

        simulate: dict[str, Any] | None | Unset
        if isinstance(self.simulate, Unset):
            simulate = UNSET
        elif isinstance(self.simulate, SimulateOptions):
            simulate = self.simulate.to_dict()
        else:
            simulate = self.simulate

        time_limit: float | None | Unset
        if isinstance(self.time_limit, Unset):
            time_limit = UNSET
        else:
            time_limit = self.time_limit

        tol = self.tol


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "agents": agents,
            "formation": formation,
        })
        if allowed_edges is not UNSET:
            field_dict["allowed_edges"] = allowed_edges
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if certificate is not UNSET:
            field_dict["certificate"] = certificate
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if forbidden_edges is not UNSET:
            field_dict["forbidden_edges"] = forbidden_edges
        if link_cost is not UNSET:
            field_dict["link_cost"] = link_cost
        if max_gain is not UNSET:
            field_dict["max_gain"] = max_gain
        if objective is not UNSET:
            field_dict["objective"] = objective
        if output is not UNSET:
            field_dict["output"] = output
        if render is not UNSET:
            field_dict["render"] = render
        if root is not UNSET:
            field_dict["root"] = root
        if rounds is not UNSET:
            field_dict["rounds"] = rounds
        if simulate is not UNSET:
            field_dict["simulate"] = simulate
        if time_limit is not UNSET:
            field_dict["time_limit"] = time_limit
        if tol is not UNSET:
            field_dict["tol"] = tol

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.edge_ref import EdgeRef # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
        d = dict(src_dict)
        def _parse_agents(data: object) -> DiagonalAgents | MatrixAgents:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_agents_input_type_0 = DiagonalAgents.from_dict(data)



                return componentsschemas_agents_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_agents_input_type_1 = MatrixAgents.from_dict(data)



            return componentsschemas_agents_input_type_1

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


        def _parse_allowed_edges(data: object) -> list[EdgeRef] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                allowed_edges_type_0 = []
                _allowed_edges_type_0 = data
                for allowed_edges_type_0_item_data in (_allowed_edges_type_0):
                    allowed_edges_type_0_item = EdgeRef.from_dict(allowed_edges_type_0_item_data)



                    allowed_edges_type_0.append(allowed_edges_type_0_item)

                return allowed_edges_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[EdgeRef] | None | Unset, data)

        allowed_edges = _parse_allowed_edges(d.pop("allowed_edges", UNSET))


        alpha = d.pop("alpha", UNSET)

        _certificate = d.pop("certificate", UNSET)
        certificate: TopologyDesignRequestCertificate | Unset
        if isinstance(_certificate,  Unset):
            certificate = UNSET
        else:
            certificate = TopologyDesignRequestCertificate(_certificate)




        _encoding = d.pop("encoding", UNSET)
        encoding: TopologyDesignRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = TopologyDesignRequestEncoding(_encoding)




        def _parse_forbidden_edges(data: object) -> list[EdgeRef] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                forbidden_edges_type_0 = []
                _forbidden_edges_type_0 = data
                for forbidden_edges_type_0_item_data in (_forbidden_edges_type_0):
                    forbidden_edges_type_0_item = EdgeRef.from_dict(forbidden_edges_type_0_item_data)



                    forbidden_edges_type_0.append(forbidden_edges_type_0_item)

                return forbidden_edges_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[EdgeRef] | None | Unset, data)

        forbidden_edges = _parse_forbidden_edges(d.pop("forbidden_edges", UNSET))


        def _parse_link_cost(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                link_cost_type_0 = cast(list[float], data)

                return link_cost_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        link_cost = _parse_link_cost(d.pop("link_cost", UNSET))


        def _parse_max_gain(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_gain = _parse_max_gain(d.pop("max_gain", UNSET))


        _objective = d.pop("objective", UNSET)
        objective: TopologyDesignRequestObjective | Unset
        if isinstance(_objective,  Unset):
            objective = UNSET
        else:
            objective = TopologyDesignRequestObjective(_objective)




        _output = d.pop("output", UNSET)
        output: TopologyDesignRequestOutput | Unset
        if isinstance(_output,  Unset):
            output = UNSET
        else:
            output = TopologyDesignRequestOutput(_output)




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


        def _parse_root(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        root = _parse_root(d.pop("root", UNSET))


        rounds = d.pop("rounds", UNSET)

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


        def _parse_time_limit(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        time_limit = _parse_time_limit(d.pop("time_limit", UNSET))


        tol = d.pop("tol", UNSET)

        topology_design_request = cls(
            agents=agents,
            formation=formation,
            allowed_edges=allowed_edges,
            alpha=alpha,
            certificate=certificate,
            encoding=encoding,
            forbidden_edges=forbidden_edges,
            link_cost=link_cost,
            max_gain=max_gain,
            objective=objective,
            output=output,
            render=render,
            root=root,
            rounds=rounds,
            simulate=simulate,
            time_limit=time_limit,
            tol=tol,
        )

        return topology_design_request

