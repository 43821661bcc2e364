from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.binary_matrix import BinaryMatrix
  from ..models.complex_vector import ComplexVector
  from ..models.dense_matrix import DenseMatrix
  from ..models.design_verification_out import DesignVerificationOut
  from ..models.edge_pair_out import EdgePairOut
  from ..models.graph_out import GraphOut
  from ..models.solver_stats_out import SolverStatsOut
  from ..models.sparse_matrix import SparseMatrix





T = TypeVar("T", bound="EigenvaluesResponse")



@_attrs_define
class EigenvaluesResponse:
    """ The chosen eigenvalues, the gain they give, and the solver's report.

        Attributes:
            closed_loop (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or
                {format: binary} (complex128).
            eigenvalues (BinaryArray | ComplexVector): A complex vector: {re, im} (real or not), or complex128 binary when
                asked.
            gain (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or {format:
                binary} (complex128).
            graph (GraphOut): The communication graph read off the closed loop (docs/theory.md §1, §4).
            objective (str): The objective optimised.
            objective_value (float | None): Recomputed on the returned numbers: the margin, ‖F‖ or the edge count.
            solver (SolverStatsOut): What the convex solver reported.
            verification (DesignVerificationOut): Verification of a formation design, with the predicted limit.
            zero_edges (list[EdgePairOut]): The requested zeros.
     """

    closed_loop: BinaryMatrix | DenseMatrix | SparseMatrix
    eigenvalues: BinaryArray | ComplexVector
    gain: BinaryMatrix | DenseMatrix | SparseMatrix
    graph: GraphOut
    objective: str
    objective_value: float | None
    solver: SolverStatsOut
    verification: DesignVerificationOut
    zero_edges: list[EdgePairOut]





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.design_verification_out import DesignVerificationOut # noqa: PLC0415
        from ..models.edge_pair_out import EdgePairOut # noqa: PLC0415
        from ..models.graph_out import GraphOut # noqa: PLC0415
        from ..models.solver_stats_out import SolverStatsOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        closed_loop: dict[str, Any]
        if isinstance(self.closed_loop, DenseMatrix):
            closed_loop = self.closed_loop.to_dict()
        elif isinstance(self.closed_loop, SparseMatrix):
            closed_loop = self.closed_loop.to_dict()
        else:
            closed_loop = self.closed_loop.to_dict()


        eigenvalues: dict[str, Any]
        if isinstance(self.eigenvalues, ComplexVector):
            eigenvalues = self.eigenvalues.to_dict()
        else:
            eigenvalues = self.eigenvalues.to_dict()


        gain: dict[str, Any]
        if isinstance(self.gain, DenseMatrix):
            gain = self.gain.to_dict()
        elif isinstance(self.gain, SparseMatrix):
            gain = self.gain.to_dict()
        else:
            gain = self.gain.to_dict()


        graph = self.graph.to_dict()

        objective = self.objective

        objective_value: float | None
        objective_value = self.objective_value

        solver = self.solver.to_dict()

        verification = self.verification.to_dict()

        zero_edges = []
        for zero_edges_item_data in self.zero_edges:
            zero_edges_item = zero_edges_item_data.to_dict()
            zero_edges.append(zero_edges_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "closed_loop": closed_loop,
            "eigenvalues": eigenvalues,
            "gain": gain,
            "graph": graph,
            "objective": objective,
            "objective_value": objective_value,
            "solver": solver,
            "verification": verification,
            "zero_edges": zero_edges,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.design_verification_out import DesignVerificationOut # noqa: PLC0415
        from ..models.edge_pair_out import EdgePairOut # noqa: PLC0415
        from ..models.graph_out import GraphOut # noqa: PLC0415
        from ..models.solver_stats_out import SolverStatsOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        d = dict(src_dict)
        def _parse_closed_loop(data: object) -> BinaryMatrix | DenseMatrix | SparseMatrix:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_out_type_0 = DenseMatrix.from_dict(data)



                return componentsschemas_matrix_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_out_type_1 = SparseMatrix.from_dict(data)



                return componentsschemas_matrix_out_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_matrix_out_type_2 = BinaryMatrix.from_dict(data)



            return componentsschemas_matrix_out_type_2

        closed_loop = _parse_closed_loop(d.pop("closed_loop"))


        def _parse_eigenvalues(data: object) -> BinaryArray | ComplexVector:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_out_type_0 = ComplexVector.from_dict(data)



                return componentsschemas_vector_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_vector_out_type_1 = BinaryArray.from_dict(data)



            return componentsschemas_vector_out_type_1

        eigenvalues = _parse_eigenvalues(d.pop("eigenvalues"))


        def _parse_gain(data: object) -> BinaryMatrix | DenseMatrix | SparseMatrix:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_out_type_0 = DenseMatrix.from_dict(data)



                return componentsschemas_matrix_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_out_type_1 = SparseMatrix.from_dict(data)



                return componentsschemas_matrix_out_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_matrix_out_type_2 = BinaryMatrix.from_dict(data)



            return componentsschemas_matrix_out_type_2

        gain = _parse_gain(d.pop("gain"))


        graph = GraphOut.from_dict(d.pop("graph"))




        objective = d.pop("objective")

        def _parse_objective_value(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        objective_value = _parse_objective_value(d.pop("objective_value"))


        solver = SolverStatsOut.from_dict(d.pop("solver"))




        verification = DesignVerificationOut.from_dict(d.pop("verification"))




        zero_edges = []
        _zero_edges = d.pop("zero_edges")
        for zero_edges_item_data in (_zero_edges):
            zero_edges_item = EdgePairOut.from_dict(zero_edges_item_data)



            zero_edges.append(zero_edges_item)


        eigenvalues_response = cls(
            closed_loop=closed_loop,
            eigenvalues=eigenvalues,
            gain=gain,
            graph=graph,
            objective=objective,
            objective_value=objective_value,
            solver=solver,
            verification=verification,
            zero_edges=zero_edges,
        )

        return eigenvalues_response

