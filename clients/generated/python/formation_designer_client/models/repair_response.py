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
  from ..models.repair_response_certificate_type_0 import RepairResponseCertificateType0
  from ..models.solver_stats_out import SolverStatsOut
  from ..models.sparse_matrix import SparseMatrix





T = TypeVar("T", bound="RepairResponse")



@_attrs_define
class RepairResponse:
    """ The repaired gain and whether Problem 1 still holds.

        Attributes:
            certificate (None | RepairResponseCertificateType0): Convex repair: the stability certificate (arrays in the
                wire format).
            change (float): ‖F̂ − F‖_F.
            closed_loop (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or
                {format: binary} (complex128).
            eigenvalues (BinaryArray | ComplexVector): A complex vector: {re, im} (real or not), or complex128 binary when
                asked.
            eigenvectors (BinaryMatrix | DenseMatrix | None | SparseMatrix): Eigenvectors of the repaired closed loop
                (columns), when computed.
            forbidden (list[EdgePairOut]): The forbidden edges, as applied.
            gain (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or {format:
                binary} (complex128).
            graph (GraphOut): The communication graph read off the closed loop (docs/theory.md §1, §4).
            method (str): The repair method used.
            original_gain (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or
                {format: binary} (complex128).
            solver (None | SolverStatsOut): Convex repair: the solver's report.
            verification (DesignVerificationOut): Verification of a formation design, with the predicted limit.
     """

    certificate: None | RepairResponseCertificateType0
    change: float
    closed_loop: BinaryMatrix | DenseMatrix | SparseMatrix
    eigenvalues: BinaryArray | ComplexVector
    eigenvectors: BinaryMatrix | DenseMatrix | None | SparseMatrix
    forbidden: list[EdgePairOut]
    gain: BinaryMatrix | DenseMatrix | SparseMatrix
    graph: GraphOut
    method: str
    original_gain: BinaryMatrix | DenseMatrix | SparseMatrix
    solver: None | SolverStatsOut
    verification: DesignVerificationOut





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.design_verification_out import DesignVerificationOut # noqa: PLC0415
        from ..models.edge_pair_out import EdgePairOut # noqa: PLC0415
        from ..models.graph_out import GraphOut # noqa: PLC0415
        from ..models.repair_response_certificate_type_0 import RepairResponseCertificateType0 # noqa: PLC0415
        from ..models.solver_stats_out import SolverStatsOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        certificate: dict[str, Any] | None
        if isinstance(self.certificate, RepairResponseCertificateType0):
            certificate = self.certificate.to_dict()
        else:
            certificate = self.certificate

        change = self.change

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


        eigenvectors: dict[str, Any] | None
        if isinstance(self.eigenvectors, DenseMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, SparseMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, BinaryMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        else:
            eigenvectors = self.eigenvectors

        forbidden = []
        for forbidden_item_data in self.forbidden:
            forbidden_item = forbidden_item_data.to_dict()
            forbidden.append(forbidden_item)



        gain: dict[str, Any]
        if isinstance(self.gain, DenseMatrix):
            gain = self.gain.to_dict()
        elif isinstance(self.gain, SparseMatrix):
            gain = self.gain.to_dict()
        else:
            gain = self.gain.to_dict()


        graph = self.graph.to_dict()

        method = self.method

        original_gain: dict[str, Any]
        if isinstance(self.original_gain, DenseMatrix):
            original_gain = self.original_gain.to_dict()
        elif isinstance(self.original_gain, SparseMatrix):
            original_gain = self.original_gain.to_dict()
        else:
            original_gain = self.original_gain.to_dict()


        solver: dict[str, Any] | None
        if isinstance(self.solver, SolverStatsOut):
            solver = self.solver.to_dict()
        else:
            solver = self.solver

        verification = self.verification.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "certificate": certificate,
            "change": change,
            "closed_loop": closed_loop,
            "eigenvalues": eigenvalues,
            "eigenvectors": eigenvectors,
            "forbidden": forbidden,
            "gain": gain,
            "graph": graph,
            "method": method,
            "original_gain": original_gain,
            "solver": solver,
            "verification": verification,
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
        from ..models.repair_response_certificate_type_0 import RepairResponseCertificateType0 # noqa: PLC0415
        from ..models.solver_stats_out import SolverStatsOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        d = dict(src_dict)
        def _parse_certificate(data: object) -> None | RepairResponseCertificateType0:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                certificate_type_0 = RepairResponseCertificateType0.from_dict(data)



                return certificate_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RepairResponseCertificateType0, data)

        certificate = _parse_certificate(d.pop("certificate"))


        change = d.pop("change")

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


        def _parse_eigenvectors(data: object) -> BinaryMatrix | DenseMatrix | None | SparseMatrix:
            if data is None:
                return data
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
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_out_type_2 = BinaryMatrix.from_dict(data)



                return componentsschemas_matrix_out_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryMatrix | DenseMatrix | None | SparseMatrix, data)

        eigenvectors = _parse_eigenvectors(d.pop("eigenvectors"))


        forbidden = []
        _forbidden = d.pop("forbidden")
        for forbidden_item_data in (_forbidden):
            forbidden_item = EdgePairOut.from_dict(forbidden_item_data)



            forbidden.append(forbidden_item)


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




        method = d.pop("method")

        def _parse_original_gain(data: object) -> BinaryMatrix | DenseMatrix | SparseMatrix:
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

        original_gain = _parse_original_gain(d.pop("original_gain"))


        def _parse_solver(data: object) -> None | SolverStatsOut:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                solver_type_0 = SolverStatsOut.from_dict(data)



                return solver_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SolverStatsOut, data)

        solver = _parse_solver(d.pop("solver"))


        verification = DesignVerificationOut.from_dict(d.pop("verification"))




        repair_response = cls(
            certificate=certificate,
            change=change,
            closed_loop=closed_loop,
            eigenvalues=eigenvalues,
            eigenvectors=eigenvectors,
            forbidden=forbidden,
            gain=gain,
            graph=graph,
            method=method,
            original_gain=original_gain,
            solver=solver,
            verification=verification,
        )

        return repair_response

