from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_matrix import BinaryMatrix
  from ..models.dense_matrix_input import DenseMatrixInput
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="MatrixAgents")



@_attrs_define
class MatrixAgents:
    """ Agents with general dynamics ``ẋ = A x + B u``, ``kind: matrix``.

        Attributes:
            a (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real numbers, or
                an object tagged by `format` (dense, coo, binary).
            b (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real numbers, or
                an object tagged by `format` (dense, coo, binary).
            kind (Literal['matrix']): Always `matrix` (may be left out: {A, B} says it).
     """

    a: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    b: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    kind: Literal['matrix']





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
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


        kind = self.kind


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "A": a,
            "B": b,
            "kind": kind,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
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


        kind = cast(Literal['matrix'] , d.pop("kind"))
        if kind != 'matrix':
            raise ValueError(f"kind must match const 'matrix', got '{kind}'")

        matrix_agents = cls(
            a=a,
            b=b,
            kind=kind,
        )

        return matrix_agents

