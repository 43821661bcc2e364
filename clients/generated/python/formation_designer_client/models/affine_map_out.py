from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.real_binary_out import RealBinaryOut
  from ..models.real_dense_out import RealDenseOut





T = TypeVar("T", bound="AffineMapOut")



@_attrs_define
class AffineMapOut:
    """ ``X = P G + 1 tᵀ``: an affine image of the formation.

        Attributes:
            description (str): What the image is, in words.
            is_similarity (bool): A rotated (or reflected), scaled, translated copy.
            linear (RealBinaryOut | RealDenseOut): A real matrix: ``{format: dense, re: rows}`` or ``{format: binary}``
                (float64).
            reflection (bool): det G < 0.
            scale (float): Mean singular value of G (s for a similarity).
            singular_values (BinaryArray | list[float]): A real vector: a JSON list, or float64 binary when asked.
            translation (BinaryArray | list[float]): A real vector: a JSON list, or float64 binary when asked.
     """

    description: str
    is_similarity: bool
    linear: RealBinaryOut | RealDenseOut
    reflection: bool
    scale: float
    singular_values: BinaryArray | list[float]
    translation: BinaryArray | list[float]





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.real_binary_out import RealBinaryOut # noqa: PLC0415
        from ..models.real_dense_out import RealDenseOut # noqa: PLC0415
        description = self.description

        is_similarity = self.is_similarity

        linear: dict[str, Any]
        if isinstance(self.linear, RealDenseOut):
            linear = self.linear.to_dict()
        else:
            linear = self.linear.to_dict()


        reflection = self.reflection

        scale = self.scale

        singular_values: dict[str, Any] | list[float]
        if isinstance(self.singular_values, list):
            singular_values = self.singular_values


        else:
            singular_values = self.singular_values.to_dict()


        translation: dict[str, Any] | list[float]
        if isinstance(self.translation, list):
            translation = self.translation


        else:
            translation = self.translation.to_dict()



        field_dict: dict[str, Any] = {}

        field_dict.update({
            "description": description,
            "is_similarity": is_similarity,
            "linear": linear,
            "reflection": reflection,
            "scale": scale,
            "singular_values": singular_values,
            "translation": translation,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.real_binary_out import RealBinaryOut # noqa: PLC0415
        from ..models.real_dense_out import RealDenseOut # noqa: PLC0415
        d = dict(src_dict)
        description = d.pop("description")

        is_similarity = d.pop("is_similarity")

        def _parse_linear(data: object) -> RealBinaryOut | RealDenseOut:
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

        linear = _parse_linear(d.pop("linear"))


        reflection = d.pop("reflection")

        scale = d.pop("scale")

        def _parse_singular_values(data: object) -> BinaryArray | list[float]:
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

        singular_values = _parse_singular_values(d.pop("singular_values"))


        def _parse_translation(data: object) -> BinaryArray | list[float]:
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

        translation = _parse_translation(d.pop("translation"))


        affine_map_out = cls(
            description=description,
            is_similarity=is_similarity,
            linear=linear,
            reflection=reflection,
            scale=scale,
            singular_values=singular_values,
            translation=translation,
        )

        return affine_map_out

