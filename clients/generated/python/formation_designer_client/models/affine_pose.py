from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.real_binary_matrix import RealBinaryMatrix
  from ..models.real_dense_matrix import RealDenseMatrix





T = TypeVar("T", bound="AffinePose")



@_attrs_define
class AffinePose:
    """ Pin the leaders at a similar copy of their points: ``s · P Rᵀ + τ`` for everyone.

        Attributes:
            rotation (list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset): R (d × d, orthogonal: R Rᵀ =
                I); default the identity.
            scale (float | Unset): s > 0. Default: 1.0.
            translation (list[float] | None | Unset): τ (d numbers); default 0.
     """

    rotation: list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset = UNSET
    scale: float | Unset = 1.0
    translation: list[float] | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.real_binary_matrix import RealBinaryMatrix # noqa: PLC0415
        from ..models.real_dense_matrix import RealDenseMatrix # noqa: PLC0415
        rotation: dict[str, Any] | list[list[float]] | None | Unset
        if isinstance(self.rotation, Unset):
            rotation = UNSET
        elif isinstance(self.rotation, list):
            rotation = []
            for componentsschemas_real_matrix_input_type_0_item_data in self.rotation:
                componentsschemas_real_matrix_input_type_0_item = componentsschemas_real_matrix_input_type_0_item_data


                rotation.append(componentsschemas_real_matrix_input_type_0_item)


        elif isinstance(self.rotation, RealDenseMatrix):
            rotation = self.rotation.to_dict()
        elif isinstance(self.rotation, RealBinaryMatrix):
            rotation = self.rotation.to_dict()
        else:
            rotation = self.rotation

        scale = self.scale

        translation: list[float] | None | Unset
        if isinstance(self.translation, Unset):
            translation = UNSET
        elif isinstance(self.translation, list):
            translation = self.translation


        else:
            translation = self.translation


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if rotation is not UNSET:
            field_dict["rotation"] = rotation
        if scale is not UNSET:
            field_dict["scale"] = scale
        if translation is not UNSET:
            field_dict["translation"] = translation

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.real_binary_matrix import RealBinaryMatrix # noqa: PLC0415
        from ..models.real_dense_matrix import RealDenseMatrix # noqa: PLC0415
        d = dict(src_dict)
        def _parse_rotation(data: object) -> list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_matrix_input_type_0 = []
                _componentsschemas_real_matrix_input_type_0 = data
                for componentsschemas_real_matrix_input_type_0_item_data in (_componentsschemas_real_matrix_input_type_0):
                    componentsschemas_real_matrix_input_type_0_item = cast(list[float], componentsschemas_real_matrix_input_type_0_item_data)

                    componentsschemas_real_matrix_input_type_0.append(componentsschemas_real_matrix_input_type_0_item)

                return componentsschemas_real_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_object_type_0 = RealDenseMatrix.from_dict(data)



                return componentsschemas_real_matrix_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_object_type_1 = RealBinaryMatrix.from_dict(data)



                return componentsschemas_real_matrix_object_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset, data)

        rotation = _parse_rotation(d.pop("rotation", UNSET))


        scale = d.pop("scale", UNSET)

        def _parse_translation(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                translation_type_0 = cast(list[float], data)

                return translation_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        translation = _parse_translation(d.pop("translation", UNSET))


        affine_pose = cls(
            rotation=rotation,
            scale=scale,
            translation=translation,
        )

        return affine_pose

