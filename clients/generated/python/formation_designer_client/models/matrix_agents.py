from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.complex_matrix import ComplexMatrix
  from ..models.dense_matrix import DenseMatrix
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="MatrixAgents")



@_attrs_define
class MatrixAgents:
    """ Agents with general dynamics ``ẋ = A x + B u``.

        Attributes:
            a (BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput): A matrix: {re, im},
                {format: dense}, {format: coo}, binary, or a plain nested array.
            b (BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput): A matrix: {re, im},
                {format: dense}, {format: coo}, binary, or a plain nested array.
     """

    a: BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput
    b: BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.complex_matrix import ComplexMatrix # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        a: dict[str, Any] | list[list[float]]
        if isinstance(self.a, ComplexMatrix):
            a = self.a.to_dict()
        elif isinstance(self.a, DenseMatrix):
            a = self.a.to_dict()
        elif isinstance(self.a, SparseMatrixInput):
            a = self.a.to_dict()
        elif isinstance(self.a, BinaryArray):
            a = self.a.to_dict()
        else:
            a = []
            for componentsschemas_matrix_input_type_4_item_data in self.a:
                componentsschemas_matrix_input_type_4_item = componentsschemas_matrix_input_type_4_item_data


                a.append(componentsschemas_matrix_input_type_4_item)




        b: dict[str, Any] | list[list[float]]
        if isinstance(self.b, ComplexMatrix):
            b = self.b.to_dict()
        elif isinstance(self.b, DenseMatrix):
            b = self.b.to_dict()
        elif isinstance(self.b, SparseMatrixInput):
            b = self.b.to_dict()
        elif isinstance(self.b, BinaryArray):
            b = self.b.to_dict()
        else:
            b = []
            for componentsschemas_matrix_input_type_4_item_data in self.b:
                componentsschemas_matrix_input_type_4_item = componentsschemas_matrix_input_type_4_item_data


                b.append(componentsschemas_matrix_input_type_4_item)





        field_dict: dict[str, Any] = {}

        field_dict.update({
            "A": a,
            "B": b,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.complex_matrix import ComplexMatrix # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        d = dict(src_dict)
        def _parse_a(data: object) -> BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_input_type_0 = ComplexMatrix.from_dict(data)



                return componentsschemas_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_input_type_1 = DenseMatrix.from_dict(data)



                return componentsschemas_matrix_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_input_type_2 = SparseMatrixInput.from_dict(data)



                return componentsschemas_matrix_input_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_input_type_3 = BinaryArray.from_dict(data)



                return componentsschemas_matrix_input_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            componentsschemas_matrix_input_type_4 = []
            _componentsschemas_matrix_input_type_4 = data
            for componentsschemas_matrix_input_type_4_item_data in (_componentsschemas_matrix_input_type_4):
                componentsschemas_matrix_input_type_4_item = cast(list[float], componentsschemas_matrix_input_type_4_item_data)

                componentsschemas_matrix_input_type_4.append(componentsschemas_matrix_input_type_4_item)

            return componentsschemas_matrix_input_type_4

        a = _parse_a(d.pop("A"))


        def _parse_b(data: object) -> BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_input_type_0 = ComplexMatrix.from_dict(data)



                return componentsschemas_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_input_type_1 = DenseMatrix.from_dict(data)



                return componentsschemas_matrix_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_input_type_2 = SparseMatrixInput.from_dict(data)



                return componentsschemas_matrix_input_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_input_type_3 = BinaryArray.from_dict(data)



                return componentsschemas_matrix_input_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            componentsschemas_matrix_input_type_4 = []
            _componentsschemas_matrix_input_type_4 = data
            for componentsschemas_matrix_input_type_4_item_data in (_componentsschemas_matrix_input_type_4):
                componentsschemas_matrix_input_type_4_item = cast(list[float], componentsschemas_matrix_input_type_4_item_data)

                componentsschemas_matrix_input_type_4.append(componentsschemas_matrix_input_type_4_item)

            return componentsschemas_matrix_input_type_4

        b = _parse_b(d.pop("B"))


        matrix_agents = cls(
            a=a,
            b=b,
        )

        return matrix_agents

