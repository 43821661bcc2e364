from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.binary_matrix import BinaryMatrix
  from ..models.complex_vector import ComplexVector
  from ..models.dense_matrix import DenseMatrix
  from ..models.graph_out import GraphOut
  from ..models.projected_column_out import ProjectedColumnOut
  from ..models.sparse_matrix import SparseMatrix
  from ..models.svg_out import SvgOut
  from ..models.trajectory_out import TrajectoryOut
  from ..models.verification_out import VerificationOut





T = TypeVar("T", bound="AssignResponse")



@_attrs_define
class AssignResponse:
    """ The gain, its closed loop, graph and verification.

        Attributes:
            block_sizes (list[int]): Jordan block sizes used.
            closed_loop (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or
                {format: binary} (complex128).
            controllable (bool): (A, B) passes the PBH controllability test.
            eigenvalues (BinaryArray | ComplexVector): A complex vector: {re, im} (real or not), or complex128 binary when
                asked.
            eigenvectors (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or
                {format: binary} (complex128).
            gain (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or {format:
                binary} (complex128).
            graph (GraphOut): The communication graph read off the closed loop (docs/theory.md §1, §4).
            projected (list[ProjectedColumnOut]): Columns replaced by projection (empty unless project was true).
            verification (VerificationOut): What was checked on the returned numbers.
            svg (None | SvgOut | Unset): Pictures, when `render` was `svg`.
            trajectory (None | TrajectoryOut | Unset): The simulated trajectory, when `simulate` was given.
     """

    block_sizes: list[int]
    closed_loop: BinaryMatrix | DenseMatrix | SparseMatrix
    controllable: bool
    eigenvalues: BinaryArray | ComplexVector
    eigenvectors: BinaryMatrix | DenseMatrix | SparseMatrix
    gain: BinaryMatrix | DenseMatrix | SparseMatrix
    graph: GraphOut
    projected: list[ProjectedColumnOut]
    verification: VerificationOut
    svg: None | SvgOut | Unset = UNSET
    trajectory: None | TrajectoryOut | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.graph_out import GraphOut # noqa: PLC0415
        from ..models.projected_column_out import ProjectedColumnOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        from ..models.svg_out import SvgOut # noqa: PLC0415
        from ..models.trajectory_out import TrajectoryOut # noqa: PLC0415
        from ..models.verification_out import VerificationOut # noqa: PLC0415
        block_sizes = self.block_sizes



        closed_loop: dict[str, Any]
        if isinstance(self.closed_loop, DenseMatrix):
            closed_loop = self.closed_loop.to_dict()
        elif isinstance(self.closed_loop, SparseMatrix):
            closed_loop = self.closed_loop.to_dict()
        else:
            closed_loop = self.closed_loop.to_dict()


        controllable = self.controllable

        eigenvalues: dict[str, Any]
        if isinstance(self.eigenvalues, ComplexVector):
            eigenvalues = self.eigenvalues.to_dict()
        else:
            eigenvalues = self.eigenvalues.to_dict()


        eigenvectors: dict[str, Any]
        if isinstance(self.eigenvectors, DenseMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, SparseMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        else:
            eigenvectors = self.eigenvectors.to_dict()


        gain: dict[str, Any]
        if isinstance(self.gain, DenseMatrix):
            gain = self.gain.to_dict()
        elif isinstance(self.gain, SparseMatrix):
            gain = self.gain.to_dict()
        else:
            gain = self.gain.to_dict()


        graph = self.graph.to_dict()

        projected = []
        for projected_item_data in self.projected:
            projected_item = projected_item_data.to_dict()
            projected.append(projected_item)



        verification = self.verification.to_dict()

        svg: dict[str, Any] | None | Unset
        if isinstance(self.svg, Unset):
            svg = UNSET
        elif isinstance(self.svg, SvgOut):
            svg = self.svg.to_dict()
        else:
            svg = self.svg

        trajectory: dict[str, Any] | None | Unset
        if isinstance(self.trajectory, Unset):
            trajectory = UNSET
        elif isinstance(self.trajectory, TrajectoryOut):
            trajectory = self.trajectory.to_dict()
        else:
            trajectory = self.trajectory


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "block_sizes": block_sizes,
            "closed_loop": closed_loop,
            "controllable": controllable,
            "eigenvalues": eigenvalues,
            "eigenvectors": eigenvectors,
            "gain": gain,
            "graph": graph,
            "projected": projected,
            "verification": verification,
        })
        if svg is not UNSET:
            field_dict["svg"] = svg
        if trajectory is not UNSET:
            field_dict["trajectory"] = trajectory

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.graph_out import GraphOut # noqa: PLC0415
        from ..models.projected_column_out import ProjectedColumnOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        from ..models.svg_out import SvgOut # noqa: PLC0415
        from ..models.trajectory_out import TrajectoryOut # noqa: PLC0415
        from ..models.verification_out import VerificationOut # noqa: PLC0415
        d = dict(src_dict)
        block_sizes = cast(list[int], d.pop("block_sizes"))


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


        controllable = d.pop("controllable")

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


        def _parse_eigenvectors(data: object) -> BinaryMatrix | DenseMatrix | SparseMatrix:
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

        eigenvectors = _parse_eigenvectors(d.pop("eigenvectors"))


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




        projected = []
        _projected = d.pop("projected")
        for projected_item_data in (_projected):
            projected_item = ProjectedColumnOut.from_dict(projected_item_data)



            projected.append(projected_item)


        verification = VerificationOut.from_dict(d.pop("verification"))




        def _parse_svg(data: object) -> None | SvgOut | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                svg_type_0 = SvgOut.from_dict(data)



                return svg_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SvgOut | Unset, data)

        svg = _parse_svg(d.pop("svg", UNSET))


        def _parse_trajectory(data: object) -> None | TrajectoryOut | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                trajectory_type_0 = TrajectoryOut.from_dict(data)



                return trajectory_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | TrajectoryOut | Unset, data)

        trajectory = _parse_trajectory(d.pop("trajectory", UNSET))


        assign_response = cls(
            block_sizes=block_sizes,
            closed_loop=closed_loop,
            controllable=controllable,
            eigenvalues=eigenvalues,
            eigenvectors=eigenvectors,
            gain=gain,
            graph=graph,
            projected=projected,
            verification=verification,
            svg=svg,
            trajectory=trajectory,
        )

        return assign_response

