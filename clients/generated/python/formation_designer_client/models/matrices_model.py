from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_matrix import BinaryMatrix
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.dense_matrix_input import DenseMatrixInput
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="MatricesModel")



@_attrs_define
class MatricesModel:
    """ Any agent ``ẋ = A x + B u`` with position ``y = C x``.

        Attributes:
            a (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real numbers, or
                an object tagged by `format` (dense, coo, binary).
            b (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real numbers, or
                an object tagged by `format` (dense, coo, binary).
            c (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im}, or the
                binary form.
            kind (Literal['matrices']): Always `matrices`.
            name (None | str | Unset): What the agent is (tables, errors).
     """

    a: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    b: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    c: BinaryVector | ComplexVectorInput | list[float]
    kind: Literal['matrices']
    name: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        a: dict[str, Any] | list[list[float]]
        if isinstance(self.a, list):
            a = []
            for componentsschemas_matrix_input_type_0_item_data in self.a:
                componentsschemas_matrix_input_type_0_item = componentsschemas_matrix_input_type_0_item_data


                a.append(componentsschemas_matrix_input_type_0_item)


        elif isinstance(self.a, DenseMatrixInput):
            a = self.a.to_dict()
        elif isinstance(self.a, SparseMatrixInput):
            a = self.a.to_dict()
        else:
            a = self.a.to_dict()


        b: dict[str, Any] | list[list[float]]
        if isinstance(self.b, list):
            b = []
            for componentsschemas_matrix_input_type_0_item_data in self.b:
                componentsschemas_matrix_input_type_0_item = componentsschemas_matrix_input_type_0_item_data


                b.append(componentsschemas_matrix_input_type_0_item)


        elif isinstance(self.b, DenseMatrixInput):
            b = self.b.to_dict()
        elif isinstance(self.b, SparseMatrixInput):
            b = self.b.to_dict()
        else:
            b = self.b.to_dict()


        c: dict[str, Any] | list[float]
        if isinstance(self.c, list):
            c = self.c


        elif isinstance(self.c, ComplexVectorInput):
            c = self.c.to_dict()
        else:
            c = self.c.to_dict()


        kind = self.kind

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "A": a,
            "B": b,
            "C": c,
            "kind": kind,
        })
        if name is not UNSET:
            field_dict["name"] = name

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        d = dict(src_dict)
        def _parse_a(data: object) -> BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput:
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

        a = _parse_a(d.pop("A"))


        def _parse_b(data: object) -> BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput:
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

        b = _parse_b(d.pop("B"))


        def _parse_c(data: object) -> BinaryVector | ComplexVectorInput | list[float]:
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

        c = _parse_c(d.pop("C"))


        kind = cast(Literal['matrices'] , d.pop("kind"))
        if kind != 'matrices':
            raise ValueError(f"kind must match const 'matrices', got '{kind}'")

        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))


        matrices_model = cls(
            a=a,
            b=b,
            c=c,
            kind=kind,
            name=name,
        )

        return matrices_model

