from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.affine_map_out import AffineMapOut
  from ..models.affine_trajectory_out import AffineTrajectoryOut
  from ..models.affine_verification_out import AffineVerificationOut
  from ..models.binary_array import BinaryArray
  from ..models.binary_matrix import BinaryMatrix
  from ..models.dense_matrix import DenseMatrix
  from ..models.real_binary_out import RealBinaryOut
  from ..models.real_dense_out import RealDenseOut
  from ..models.sparse_matrix import SparseMatrix





T = TypeVar("T", bound="AffineResponse")



@_attrs_define
class AffineResponse:
    """ An affine formation design: anchors, closed loop, affine control, verification.

        Attributes:
            anchors (list[list[int]]): N × (d + 1) anchors, −1 rows for leaders (rows of integers, always).
            closed_loop (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or
                {format: binary} (complex128).
            dimension (int): d (2 or 3).
            eigenvalues (BinaryArray | list[float]): A real vector: a JSON list, or float64 binary when asked.
            gain (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or {format:
                binary} (complex128).
            leaders (list[int]): The d + 1 leaders (sorted).
            limit (None | RealBinaryOut | RealDenseOut): X(∞) (N × d), when it can be predicted.
            offset (RealBinaryOut | RealDenseOut): A real matrix: ``{format: dense, re: rows}`` or ``{format: binary}``
                (float64).
            order (list[int]): Leaders first; every follower after its anchors.
            predicted_map (AffineMapOut | None): The limit's map from P for `initial_positions` (pinned: target_map).
            target_map (AffineMapOut | None): Pinned: the limit's map from P.
            targets (None | RealBinaryOut | RealDenseOut): Pinned leaders' targets, leaders' order.
            trajectory (AffineTrajectoryOut | None): With `simulate`.
            verification (AffineVerificationOut): What was checked on the returned closed loop (docs/affine.md).
            weights (RealBinaryOut | RealDenseOut): A real matrix: ``{format: dense, re: rows}`` or ``{format: binary}``
                (float64).
     """

    anchors: list[list[int]]
    closed_loop: BinaryMatrix | DenseMatrix | SparseMatrix
    dimension: int
    eigenvalues: BinaryArray | list[float]
    gain: BinaryMatrix | DenseMatrix | SparseMatrix
    leaders: list[int]
    limit: None | RealBinaryOut | RealDenseOut
    offset: RealBinaryOut | RealDenseOut
    order: list[int]
    predicted_map: AffineMapOut | None
    target_map: AffineMapOut | None
    targets: None | RealBinaryOut | RealDenseOut
    trajectory: AffineTrajectoryOut | None
    verification: AffineVerificationOut
    weights: RealBinaryOut | RealDenseOut





    def to_dict(self) -> dict[str, Any]:
        from ..models.affine_map_out import AffineMapOut # noqa: PLC0415
        from ..models.affine_trajectory_out import AffineTrajectoryOut # noqa: PLC0415
        from ..models.affine_verification_out import AffineVerificationOut # noqa: PLC0415
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.real_binary_out import RealBinaryOut # noqa: PLC0415
        from ..models.real_dense_out import RealDenseOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        anchors = []
        for anchors_item_data in self.anchors:
            anchors_item = anchors_item_data


            anchors.append(anchors_item)



        closed_loop: dict[str, Any]
        if isinstance(self.closed_loop, DenseMatrix):
            closed_loop = self.closed_loop.to_dict()
        elif isinstance(self.closed_loop, SparseMatrix):
            closed_loop = self.closed_loop.to_dict()
        else:
            closed_loop = self.closed_loop.to_dict()


        dimension = self.dimension

        eigenvalues: dict[str, Any] | list[float]
        if isinstance(self.eigenvalues, list):
            eigenvalues = self.eigenvalues


        else:
            eigenvalues = self.eigenvalues.to_dict()


        gain: dict[str, Any]
        if isinstance(self.gain, DenseMatrix):
            gain = self.gain.to_dict()
        elif isinstance(self.gain, SparseMatrix):
            gain = self.gain.to_dict()
        else:
            gain = self.gain.to_dict()


        leaders = self.leaders



        limit: dict[str, Any] | None
        if isinstance(self.limit, RealDenseOut):
            limit = self.limit.to_dict()
        elif isinstance(self.limit, RealBinaryOut):
            limit = self.limit.to_dict()
        else:
            limit = self.limit

        offset: dict[str, Any]
        if isinstance(self.offset, RealDenseOut):
            offset = self.offset.to_dict()
        else:
            offset = self.offset.to_dict()


        order = self.order



        predicted_map: dict[str, Any] | None
        if isinstance(self.predicted_map, AffineMapOut):
            predicted_map = self.predicted_map.to_dict()
        else:
            predicted_map = self.predicted_map

        target_map: dict[str, Any] | None
        if isinstance(self.target_map, AffineMapOut):
            target_map = self.target_map.to_dict()
        else:
            target_map = self.target_map

        targets: dict[str, Any] | None
        if isinstance(self.targets, RealDenseOut):
            targets = self.targets.to_dict()
        elif isinstance(self.targets, RealBinaryOut):
            targets = self.targets.to_dict()
        else:
            targets = self.targets

        trajectory: dict[str, Any] | None
        if isinstance(self.trajectory, AffineTrajectoryOut):
            trajectory = self.trajectory.to_dict()
        else:
            trajectory = self.trajectory

        verification = self.verification.to_dict()

        weights: dict[str, Any]
        if isinstance(self.weights, RealDenseOut):
            weights = self.weights.to_dict()
        else:
            weights = self.weights.to_dict()



        field_dict: dict[str, Any] = {}

        field_dict.update({
            "anchors": anchors,
            "closed_loop": closed_loop,
            "dimension": dimension,
            "eigenvalues": eigenvalues,
            "gain": gain,
            "leaders": leaders,
            "limit": limit,
            "offset": offset,
            "order": order,
            "predicted_map": predicted_map,
            "target_map": target_map,
            "targets": targets,
            "trajectory": trajectory,
            "verification": verification,
            "weights": weights,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.affine_map_out import AffineMapOut # noqa: PLC0415
        from ..models.affine_trajectory_out import AffineTrajectoryOut # noqa: PLC0415
        from ..models.affine_verification_out import AffineVerificationOut # noqa: PLC0415
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.real_binary_out import RealBinaryOut # noqa: PLC0415
        from ..models.real_dense_out import RealDenseOut # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        d = dict(src_dict)
        anchors = []
        _anchors = d.pop("anchors")
        for anchors_item_data in (_anchors):
            anchors_item = cast(list[int], anchors_item_data)

            anchors.append(anchors_item)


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


        dimension = d.pop("dimension")

        def _parse_eigenvalues(data: object) -> BinaryArray | list[float]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_vector_out_type_0 = cast(list[float], data)

                return componentsschemas_real_vector_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_vector_out_type_1 = BinaryArray.from_dict(data)



            return componentsschemas_real_vector_out_type_1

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


        leaders = cast(list[int], d.pop("leaders"))


        def _parse_limit(data: object) -> None | RealBinaryOut | RealDenseOut:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_out_type_0 = RealDenseOut.from_dict(data)



                return componentsschemas_real_matrix_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_out_type_1 = RealBinaryOut.from_dict(data)



                return componentsschemas_real_matrix_out_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RealBinaryOut | RealDenseOut, data)

        limit = _parse_limit(d.pop("limit"))


        def _parse_offset(data: object) -> RealBinaryOut | RealDenseOut:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_out_type_0 = RealDenseOut.from_dict(data)



                return componentsschemas_real_matrix_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_matrix_out_type_1 = RealBinaryOut.from_dict(data)



            return componentsschemas_real_matrix_out_type_1

        offset = _parse_offset(d.pop("offset"))


        order = cast(list[int], d.pop("order"))


        def _parse_predicted_map(data: object) -> AffineMapOut | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                predicted_map_type_0 = AffineMapOut.from_dict(data)



                return predicted_map_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AffineMapOut | None, data)

        predicted_map = _parse_predicted_map(d.pop("predicted_map"))


        def _parse_target_map(data: object) -> AffineMapOut | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                target_map_type_0 = AffineMapOut.from_dict(data)



                return target_map_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AffineMapOut | None, data)

        target_map = _parse_target_map(d.pop("target_map"))


        def _parse_targets(data: object) -> None | RealBinaryOut | RealDenseOut:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_out_type_0 = RealDenseOut.from_dict(data)



                return componentsschemas_real_matrix_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_out_type_1 = RealBinaryOut.from_dict(data)



                return componentsschemas_real_matrix_out_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RealBinaryOut | RealDenseOut, data)

        targets = _parse_targets(d.pop("targets"))


        def _parse_trajectory(data: object) -> AffineTrajectoryOut | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                trajectory_type_0 = AffineTrajectoryOut.from_dict(data)



                return trajectory_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AffineTrajectoryOut | None, data)

        trajectory = _parse_trajectory(d.pop("trajectory"))


        verification = AffineVerificationOut.from_dict(d.pop("verification"))




        def _parse_weights(data: object) -> RealBinaryOut | RealDenseOut:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_out_type_0 = RealDenseOut.from_dict(data)



                return componentsschemas_real_matrix_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_matrix_out_type_1 = RealBinaryOut.from_dict(data)



            return componentsschemas_real_matrix_out_type_1

        weights = _parse_weights(d.pop("weights"))


        affine_response = cls(
            anchors=anchors,
            closed_loop=closed_loop,
            dimension=dimension,
            eigenvalues=eigenvalues,
            gain=gain,
            leaders=leaders,
            limit=limit,
            offset=offset,
            order=order,
            predicted_map=predicted_map,
            target_map=target_map,
            targets=targets,
            trajectory=trajectory,
            verification=verification,
            weights=weights,
        )

        return affine_response

