from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.formation_request_encoding import FormationRequestEncoding
from ..models.formation_request_output import FormationRequestOutput
from ..models.formation_request_topology import FormationRequestTopology
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_matrix import BinaryMatrix
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.dense_matrix_input import DenseMatrixInput
  from ..models.diagonal_agents import DiagonalAgents
  from ..models.matrix_agents import MatrixAgents
  from ..models.simulate_options import SimulateOptions
  from ..models.sparse_matrix_input import SparseMatrixInput
  from ..models.team_agents import TeamAgents





T = TypeVar("T", bound="FormationRequest")



@_attrs_define
class FormationRequest:
    """ Problem 1: drive the agents to c·f for any initial state (Proposition 1).

        Attributes:
            agents (DiagonalAgents | MatrixAgents | TeamAgents): The agents' dynamics: {kind: diagonal, a, b}, {kind:
                matrix, A, B}, or {kind: team, models, count | kinds} for agents with their own dynamics (docs/teams.md: star,
                line, tree, custom; followers use only their parent's position).
            formation (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im},
                or the binary form.
            block_sizes (list[int] | None | Unset): custom only: Jordan block sizes.
            eigenvalues (BinaryVector | ComplexVectorInput | list[float] | None | Unset): star/tree: per agent (0 at the
                root) or for the n − 1 others; custom: one per eigenvector column. Default −margin.
            eigenvectors (BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset): custom
                only: n×n eigenvectors as columns, f the column of 0.
            encoding (FormationRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re, im}.
                `base64`: arrays in the binary form {dtype, shape, base64}. Default: FormationRequestEncoding.JSON.
            margin (float | Unset): Convergence rate of the structured designs. Default: 1.0.
            output (FormationRequestOutput | Unset): Matrix form of the answer: `auto` (dense for dense designs, coo for
                structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo). Default:
                FormationRequestOutput.AUTO.
            parent (list[int] | None | Unset): tree only: parent[i] is the agent i listens to, −1 at the root.
            render (Literal['svg'] | None | Unset): `svg` adds `svg.graph` (and `svg.trajectory` with `simulate`) to the
                answer: pictures drawn by designer.plot.
            root (int | None | Unset): star/line/tree: the root agent.
            simulate (None | SimulateOptions | Unset): Also simulate the design and return `trajectory`.
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
            topology (FormationRequestTopology | Unset): star, cycle, line, tree: O(n) closed forms answered sparse
                (docs/theory.md §4); custom: the given eigenstructure, through exact assignment (O(n³)). Default:
                FormationRequestTopology.STAR.
     """

    agents: DiagonalAgents | MatrixAgents | TeamAgents
    formation: BinaryVector | ComplexVectorInput | list[float]
    block_sizes: list[int] | None | Unset = UNSET
    eigenvalues: BinaryVector | ComplexVectorInput | list[float] | None | Unset = UNSET
    eigenvectors: BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset = UNSET
    encoding: FormationRequestEncoding | Unset = FormationRequestEncoding.JSON
    margin: float | Unset = 1.0
    output: FormationRequestOutput | Unset = FormationRequestOutput.AUTO
    parent: list[int] | None | Unset = UNSET
    render: Literal['svg'] | None | Unset = UNSET
    root: int | None | Unset = UNSET
    simulate: None | SimulateOptions | Unset = UNSET
    tol: float | Unset = 1e-09
    topology: FormationRequestTopology | Unset = FormationRequestTopology.STAR





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        from ..models.team_agents import TeamAgents # noqa: PLC0415
        agents: dict[str, Any]
        if isinstance(self.agents, DiagonalAgents):
            agents = self.agents.to_dict()
        elif isinstance(self.agents, MatrixAgents):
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


        block_sizes: list[int] | None | Unset
        if isinstance(self.block_sizes, Unset):
            block_sizes = UNSET
        elif isinstance(self.block_sizes, list):
            block_sizes = self.block_sizes


        else:
            block_sizes = self.block_sizes

        eigenvalues: dict[str, Any] | list[float] | None | Unset
        if isinstance(self.eigenvalues, Unset):
            eigenvalues = UNSET
        elif isinstance(self.eigenvalues, list):
            eigenvalues = self.eigenvalues


        elif isinstance(self.eigenvalues, ComplexVectorInput):
            eigenvalues = self.eigenvalues.to_dict()
        elif isinstance(self.eigenvalues, BinaryVector):
            eigenvalues = self.eigenvalues.to_dict()
        else:
            eigenvalues = self.eigenvalues

        eigenvectors: dict[str, Any] | list[list[float]] | None | Unset
        if isinstance(self.eigenvectors, Unset):
            eigenvectors = UNSET
        elif isinstance(self.eigenvectors, list):
            eigenvectors = []
            for componentsschemas_matrix_input_type_0_item_data in self.eigenvectors:
                componentsschemas_matrix_input_type_0_item = componentsschemas_matrix_input_type_0_item_data


                eigenvectors.append(componentsschemas_matrix_input_type_0_item)


        elif isinstance(self.eigenvectors, DenseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, SparseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, BinaryMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        else:
            eigenvectors = self.eigenvectors

        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        margin = self.margin

        output: str | Unset = UNSET
        if not isinstance(self.output, Unset):
            output = self.output.value


        parent: list[int] | None | Unset
        if isinstance(self.parent, Unset):
            parent = UNSET
        elif isinstance(self.parent, list):
            parent = self.parent


        else:
            parent = self.parent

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

        simulate: dict[str, Any] | None | Unset
        if isinstance(self.simulate, Unset):
            simulate = UNSET
        elif isinstance(self.simulate, SimulateOptions):
            simulate = self.simulate.to_dict()
        else:
            simulate = self.simulate

        tol = self.tol

        topology: str | Unset = UNSET
        if not isinstance(self.topology, Unset):
            topology = self.topology.value



        field_dict: dict[str, Any] = {}

        field_dict.update({
            "agents": agents,
            "formation": formation,
        })
        if block_sizes is not UNSET:
            field_dict["block_sizes"] = block_sizes
        if eigenvalues is not UNSET:
            field_dict["eigenvalues"] = eigenvalues
        if eigenvectors is not UNSET:
            field_dict["eigenvectors"] = eigenvectors
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if margin is not UNSET:
            field_dict["margin"] = margin
        if output is not UNSET:
            field_dict["output"] = output
        if parent is not UNSET:
            field_dict["parent"] = parent
        if render is not UNSET:
            field_dict["render"] = render
        if root is not UNSET:
            field_dict["root"] = root
        if simulate is not UNSET:
            field_dict["simulate"] = simulate
        if tol is not UNSET:
            field_dict["tol"] = tol
        if topology is not UNSET:
            field_dict["topology"] = topology

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        from ..models.team_agents import TeamAgents # noqa: PLC0415
        d = dict(src_dict)
        def _parse_agents(data: object) -> DiagonalAgents | MatrixAgents | TeamAgents:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                agents_type_0 = DiagonalAgents.from_dict(data)



                return agents_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                agents_type_1 = MatrixAgents.from_dict(data)



                return agents_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            agents_type_2 = TeamAgents.from_dict(data)



            return agents_type_2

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


        def _parse_block_sizes(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                block_sizes_type_0 = cast(list[int], data)

                return block_sizes_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        block_sizes = _parse_block_sizes(d.pop("block_sizes", UNSET))


        def _parse_eigenvalues(data: object) -> BinaryVector | ComplexVectorInput | list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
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
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_2 = BinaryVector.from_dict(data)



                return componentsschemas_vector_input_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryVector | ComplexVectorInput | list[float] | None | Unset, data)

        eigenvalues = _parse_eigenvalues(d.pop("eigenvalues", UNSET))


        def _parse_eigenvectors(data: object) -> BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_matrix_input_type_0 = []
                _componentsschemas_matrix_input_type_0 = data
                for componentsschemas_matrix_input_type_0_item_data in (_componentsschemas_matrix_input_type_0):
                    componentsschemas_matrix_input_type_0_item = cast(list[float], componentsschemas_matrix_input_type_0_item_data)

                    componentsschemas_matrix_input_type_0.append(componentsschemas_matrix_input_type_0_item)

                return componentsschemas_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_0 = DenseMatrixInput.from_dict(data)



                return componentsschemas_matrix_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_1 = SparseMatrixInput.from_dict(data)



                return componentsschemas_matrix_object_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_2 = BinaryMatrix.from_dict(data)



                return componentsschemas_matrix_object_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset, data)

        eigenvectors = _parse_eigenvectors(d.pop("eigenvectors", UNSET))


        _encoding = d.pop("encoding", UNSET)
        encoding: FormationRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = FormationRequestEncoding(_encoding)




        margin = d.pop("margin", UNSET)

        _output = d.pop("output", UNSET)
        output: FormationRequestOutput | Unset
        if isinstance(_output,  Unset):
            output = UNSET
        else:
            output = FormationRequestOutput(_output)




        def _parse_parent(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                parent_type_0 = cast(list[int], data)

                return parent_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        parent = _parse_parent(d.pop("parent", UNSET))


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

        _topology = d.pop("topology", UNSET)
        topology: FormationRequestTopology | Unset
        if isinstance(_topology,  Unset):
            topology = UNSET
        else:
            topology = FormationRequestTopology(_topology)




        formation_request = cls(
            agents=agents,
            formation=formation,
            block_sizes=block_sizes,
            eigenvalues=eigenvalues,
            eigenvectors=eigenvectors,
            encoding=encoding,
            margin=margin,
            output=output,
            parent=parent,
            render=render,
            root=root,
            simulate=simulate,
            tol=tol,
            topology=topology,
        )

        return formation_request

