from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.eigenvalues_request_encoding import EigenvaluesRequestEncoding
from ..models.eigenvalues_request_gain_norm import EigenvaluesRequestGainNorm
from ..models.eigenvalues_request_objective import EigenvaluesRequestObjective
from ..models.eigenvalues_request_output import EigenvaluesRequestOutput
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.binary_matrix import BinaryMatrix
  from ..models.dense_matrix_input import DenseMatrixInput
  from ..models.diagonal_agents import DiagonalAgents
  from ..models.edge_ref import EdgeRef
  from ..models.fixed_eigenvalue import FixedEigenvalue
  from ..models.matrix_agents import MatrixAgents
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="EigenvaluesRequest")



@_attrs_define
class EigenvaluesRequest:
    """ Choose eigenvalues for fixed eigenvectors by convex optimisation (docs/theory.md §6).

        Attributes:
            agents (DiagonalAgents | MatrixAgents): The agents: ``{kind: diagonal, a, b}`` or ``{kind: matrix, A, B}`` (full
                matrices).
            eigenvectors (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real
                numbers, or an object tagged by `format` (dense, coo, binary).
            encoding (EigenvaluesRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re,
                im}. `base64`: arrays in the binary form {dtype, shape, base64}. Default: EigenvaluesRequestEncoding.JSON.
            fixed (list[FixedEigenvalue] | Unset): Eigenvalues to keep as given.
            formation_index (int | Unset): Which column of V is f. Default: 0.
            gain_norm (EigenvaluesRequestGainNorm | Unset): Norm of the gain bound. Default: EigenvaluesRequestGainNorm.FRO.
            margin (float | None | Unset): Required convergence rate.
            max_gain (float | None | Unset): Bound on ‖F‖ (required for objective margin).
            objective (EigenvaluesRequestObjective | Unset): margin: fastest convergence with ‖F‖ ≤ max_gain; gain: smallest
                ‖F‖ with rate ≥ margin; sparsity: fewest edges (reweighted ℓ1). Default: EigenvaluesRequestObjective.MARGIN.
            output (EigenvaluesRequestOutput | Unset): Matrix form of the answer: `auto` (dense for dense designs, coo for
                structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo). Default:
                EigenvaluesRequestOutput.AUTO.
            real_gain (bool | None | Unset): Ask for a real gain (default: whenever the data allow it).
            rounds (int | Unset): Reweighting rounds for sparsity. Default: 3.
            separation (float | None | Unset): Force distinct eigenvalues this far apart (real parts).
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
            zero_edges (list[EdgeRef] | Unset): Edges that must be absent: M[target, source] = 0.
     """

    agents: DiagonalAgents | MatrixAgents
    eigenvectors: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    encoding: EigenvaluesRequestEncoding | Unset = EigenvaluesRequestEncoding.JSON
    fixed: list[FixedEigenvalue] | Unset = UNSET
    formation_index: int | Unset = 0
    gain_norm: EigenvaluesRequestGainNorm | Unset = EigenvaluesRequestGainNorm.FRO
    margin: float | None | Unset = UNSET
    max_gain: float | None | Unset = UNSET
    objective: EigenvaluesRequestObjective | Unset = EigenvaluesRequestObjective.MARGIN
    output: EigenvaluesRequestOutput | Unset = EigenvaluesRequestOutput.AUTO
    real_gain: bool | None | Unset = UNSET
    rounds: int | Unset = 3
    separation: float | None | Unset = UNSET
    tol: float | Unset = 1e-09
    zero_edges: list[EdgeRef] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.edge_ref import EdgeRef # noqa: PLC0415
        from ..models.fixed_eigenvalue import FixedEigenvalue # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        agents: dict[str, Any]
        if isinstance(self.agents, DiagonalAgents):
            agents = self.agents.to_dict()
        else:
            agents = self.agents.to_dict()


        eigenvectors: dict[str, Any] | list[list[float]]
        if isinstance(self.eigenvectors, list):
            eigenvectors = []
            for componentsschemas_matrix_input_type_0_item_data in self.eigenvectors:
                componentsschemas_matrix_input_type_0_item = componentsschemas_matrix_input_type_0_item_data


                eigenvectors.append(componentsschemas_matrix_input_type_0_item)


        elif isinstance(self.eigenvectors, DenseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, SparseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        else:
            eigenvectors = self.eigenvectors.to_dict()


        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        fixed: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.fixed, Unset):
            fixed = []
            for fixed_item_data in self.fixed:
                fixed_item = fixed_item_data.to_dict()
                fixed.append(fixed_item)



        formation_index = self.formation_index

        gain_norm: str | Unset = UNSET
        if not isinstance(self.gain_norm, Unset):
            gain_norm = self.gain_norm.value


        margin: float | None | Unset
        if isinstance(self.margin, Unset):
            margin = UNSET
        else:
            margin = self.margin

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


        real_gain: bool | None | Unset
        if isinstance(self.real_gain, Unset):
            real_gain = UNSET
        else:
            real_gain = self.real_gain

        rounds = self.rounds

        separation: float | None | Unset
        if isinstance(self.separation, Unset):
            separation = UNSET
        else:
            separation = self.separation

        tol = self.tol

        zero_edges: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.zero_edges, Unset):
            zero_edges = []
            for zero_edges_item_data in self.zero_edges:
                zero_edges_item = zero_edges_item_data.to_dict()
                zero_edges.append(zero_edges_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "agents": agents,
            "eigenvectors": eigenvectors,
        })
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if fixed is not UNSET:
            field_dict["fixed"] = fixed
        if formation_index is not UNSET:
            field_dict["formation_index"] = formation_index
        if gain_norm is not UNSET:
            field_dict["gain_norm"] = gain_norm
        if margin is not UNSET:
            field_dict["margin"] = margin
        if max_gain is not UNSET:
            field_dict["max_gain"] = max_gain
        if objective is not UNSET:
            field_dict["objective"] = objective
        if output is not UNSET:
            field_dict["output"] = output
        if real_gain is not UNSET:
            field_dict["real_gain"] = real_gain
        if rounds is not UNSET:
            field_dict["rounds"] = rounds
        if separation is not UNSET:
            field_dict["separation"] = separation
        if tol is not UNSET:
            field_dict["tol"] = tol
        if zero_edges is not UNSET:
            field_dict["zero_edges"] = zero_edges

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.edge_ref import EdgeRef # noqa: PLC0415
        from ..models.fixed_eigenvalue import FixedEigenvalue # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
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


        def _parse_eigenvectors(data: object) -> BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput:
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
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_matrix_object_type_2 = BinaryMatrix.from_dict(data)



            return componentsschemas_matrix_object_type_2

        eigenvectors = _parse_eigenvectors(d.pop("eigenvectors"))


        _encoding = d.pop("encoding", UNSET)
        encoding: EigenvaluesRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = EigenvaluesRequestEncoding(_encoding)




        _fixed = d.pop("fixed", UNSET)
        fixed: list[FixedEigenvalue] | Unset = UNSET
        if _fixed is not UNSET:
            fixed = []
            for fixed_item_data in _fixed:
                fixed_item = FixedEigenvalue.from_dict(fixed_item_data)



                fixed.append(fixed_item)


        formation_index = d.pop("formation_index", UNSET)

        _gain_norm = d.pop("gain_norm", UNSET)
        gain_norm: EigenvaluesRequestGainNorm | Unset
        if isinstance(_gain_norm,  Unset):
            gain_norm = UNSET
        else:
            gain_norm = EigenvaluesRequestGainNorm(_gain_norm)




        def _parse_margin(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        margin = _parse_margin(d.pop("margin", UNSET))


        def _parse_max_gain(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_gain = _parse_max_gain(d.pop("max_gain", UNSET))


        _objective = d.pop("objective", UNSET)
        objective: EigenvaluesRequestObjective | Unset
        if isinstance(_objective,  Unset):
            objective = UNSET
        else:
            objective = EigenvaluesRequestObjective(_objective)




        _output = d.pop("output", UNSET)
        output: EigenvaluesRequestOutput | Unset
        if isinstance(_output,  Unset):
            output = UNSET
        else:
            output = EigenvaluesRequestOutput(_output)




        def _parse_real_gain(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        real_gain = _parse_real_gain(d.pop("real_gain", UNSET))


        rounds = d.pop("rounds", UNSET)

        def _parse_separation(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        separation = _parse_separation(d.pop("separation", UNSET))


        tol = d.pop("tol", UNSET)

        _zero_edges = d.pop("zero_edges", UNSET)
        zero_edges: list[EdgeRef] | Unset = UNSET
        if _zero_edges is not UNSET:
            zero_edges = []
            for zero_edges_item_data in _zero_edges:
                zero_edges_item = EdgeRef.from_dict(zero_edges_item_data)



                zero_edges.append(zero_edges_item)


        eigenvalues_request = cls(
            agents=agents,
            eigenvectors=eigenvectors,
            encoding=encoding,
            fixed=fixed,
            formation_index=formation_index,
            gain_norm=gain_norm,
            margin=margin,
            max_gain=max_gain,
            objective=objective,
            output=output,
            real_gain=real_gain,
            rounds=rounds,
            separation=separation,
            tol=tol,
            zero_edges=zero_edges,
        )

        return eigenvalues_request

