from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.design_response_problem import DesignResponseProblem
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.binary_matrix import BinaryMatrix
  from ..models.complex_vector import ComplexVector
  from ..models.dense_matrix import DenseMatrix
  from ..models.design_response_extras import DesignResponseExtras
  from ..models.design_response_structure import DesignResponseStructure
  from ..models.design_verification_out import DesignVerificationOut
  from ..models.graph_out import GraphOut
  from ..models.sparse_matrix import SparseMatrix
  from ..models.svg_out import SvgOut
  from ..models.trajectory_out import TrajectoryOut





T = TypeVar("T", bound="DesignResponse")



@_attrs_define
class DesignResponse:
    """ A formation design: the gain, its closed loop, graph and verification.

        Attributes:
            block_sizes (list[int]): Jordan block sizes matching the eigenvalues.
            closed_loop (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or
                {format: binary} (complex128).
            eigenvalues (BinaryArray | ComplexVector): A complex vector: {re, im} (real or not), or complex128 binary when
                asked.
            eigenvectors (BinaryMatrix | DenseMatrix | None | SparseMatrix): V, when the design went through a dense
                eigenstructure.
            extras (DesignResponseExtras): Problem-specific data: rigid size, leaders, leader distance; circular rate,
                target index; convex solver reports.
            formation (BinaryArray | ComplexVector): A complex vector: {re, im} (real or not), or complex128 binary when
                asked.
            gain (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or {format:
                binary} (complex128).
            graph (GraphOut): The communication graph read off the closed loop (docs/theory.md §1, §4).
            problem (DesignResponseProblem): Problem 1, 2 or 3 of the paper.
            structure (DesignResponseStructure): Closed-form data of structured designs (kind, parent, root, groups, …).
            topology (str): star, cycle, line, tree, custom, hierarchical, …
            verification (DesignVerificationOut): Verification of a formation design, with the predicted limit.
            svg (None | SvgOut | Unset): Pictures, when `render` was `svg`.
            trajectory (None | TrajectoryOut | Unset): The simulated trajectory, when `simulate` was given.
     """

    block_sizes: list[int]
    closed_loop: BinaryMatrix | DenseMatrix | SparseMatrix
    eigenvalues: BinaryArray | ComplexVector
    eigenvectors: BinaryMatrix | DenseMatrix | None | SparseMatrix
    extras: DesignResponseExtras
    formation: BinaryArray | ComplexVector
    gain: BinaryMatrix | DenseMatrix | SparseMatrix
    graph: GraphOut
    problem: DesignResponseProblem
    structure: DesignResponseStructure
    topology: str
    verification: DesignVerificationOut
    svg: None | SvgOut | Unset = UNSET
    trajectory: None | TrajectoryOut | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.design_response_extras import DesignResponseExtras # noqa: PLC0415
        from ..models.design_response_structure import DesignResponseStructure # noqa: PLC0415
        from ..models.design_verification_out import DesignVerificationOut # noqa: PLC0415
        from ..models.graph_out import GraphOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        from ..models.svg_out import SvgOut # noqa: PLC0415
        from ..models.trajectory_out import TrajectoryOut # noqa: PLC0415
        block_sizes = self.block_sizes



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

        extras = self.extras.to_dict()

        formation: dict[str, Any]
        if isinstance(self.formation, ComplexVector):
            formation = self.formation.to_dict()
        else:
            formation = self.formation.to_dict()


        gain: dict[str, Any]
        if isinstance(self.gain, DenseMatrix):
            gain = self.gain.to_dict()
        elif isinstance(self.gain, SparseMatrix):
            gain = self.gain.to_dict()
        else:
            gain = self.gain.to_dict()


        graph = self.graph.to_dict()

        problem = self.problem.value

        structure = self.structure.to_dict()

        topology = self.topology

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
            "eigenvalues": eigenvalues,
            "eigenvectors": eigenvectors,
            "extras": extras,
            "formation": formation,
            "gain": gain,
            "graph": graph,
            "problem": problem,
            "structure": structure,
            "topology": topology,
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
        from ..models.design_response_extras import DesignResponseExtras # noqa: PLC0415
        from ..models.design_response_structure import DesignResponseStructure # noqa: PLC0415
        from ..models.design_verification_out import DesignVerificationOut # noqa: PLC0415
        from ..models.graph_out import GraphOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        from ..models.svg_out import SvgOut # noqa: PLC0415
        from ..models.trajectory_out import TrajectoryOut # noqa: PLC0415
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


        extras = DesignResponseExtras.from_dict(d.pop("extras"))




        def _parse_formation(data: object) -> BinaryArray | ComplexVector:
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

        formation = _parse_formation(d.pop("formation"))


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




        problem = DesignResponseProblem(d.pop("problem"))




        structure = DesignResponseStructure.from_dict(d.pop("structure"))




        topology = d.pop("topology")

        verification = DesignVerificationOut.from_dict(d.pop("verification"))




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


        design_response = cls(
            block_sizes=block_sizes,
            closed_loop=closed_loop,
            eigenvalues=eigenvalues,
            eigenvectors=eigenvectors,
            extras=extras,
            formation=formation,
            gain=gain,
            graph=graph,
            problem=problem,
            structure=structure,
            topology=topology,
            verification=verification,
            svg=svg,
            trajectory=trajectory,
        )

        return design_response

