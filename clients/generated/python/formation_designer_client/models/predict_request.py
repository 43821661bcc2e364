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
  from ..models.complex_matrix import ComplexMatrix
  from ..models.complex_vector import ComplexVector
  from ..models.dense_matrix import DenseMatrix
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="PredictRequest")



@_attrs_define
class PredictRequest:
    """ Predict the communication graph of M = V J V⁻¹ without computing a gain (Theorem 2).

        Attributes:
            eigenvalues (BinaryArray | ComplexVector | list[float]): A vector: {re, im}, a plain array of real numbers, or
                the binary form.
            eigenvectors (BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput): A matrix: {re,
                im}, {format: dense}, {format: coo}, binary, or a plain nested array.
            block_sizes (list[int] | None | Unset): Jordan block sizes summing to n (default all 1).
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
     """

    eigenvalues: BinaryArray | ComplexVector | list[float]
    eigenvectors: BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput
    block_sizes: list[int] | None | Unset = UNSET
    tol: float | Unset = 1e-09





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.complex_matrix import ComplexMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        eigenvalues: dict[str, Any] | list[float]
        if isinstance(self.eigenvalues, ComplexVector):
            eigenvalues = self.eigenvalues.to_dict()
        elif isinstance(self.eigenvalues, BinaryArray):
            eigenvalues = self.eigenvalues.to_dict()
        else:
            eigenvalues = self.eigenvalues




        eigenvectors: dict[str, Any] | list[list[float]]
        if isinstance(self.eigenvectors, ComplexMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, DenseMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, SparseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, BinaryArray):
            eigenvectors = self.eigenvectors.to_dict()
        else:
            eigenvectors = []
            for componentsschemas_matrix_input_type_4_item_data in self.eigenvectors:
                componentsschemas_matrix_input_type_4_item = componentsschemas_matrix_input_type_4_item_data


                eigenvectors.append(componentsschemas_matrix_input_type_4_item)




        block_sizes: list[int] | None | Unset
        if isinstance(self.block_sizes, Unset):
            block_sizes = UNSET
        elif isinstance(self.block_sizes, list):
            block_sizes = self.block_sizes


        else:
            block_sizes = self.block_sizes

        tol = self.tol


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "eigenvalues": eigenvalues,
            "eigenvectors": eigenvectors,
        })
        if block_sizes is not UNSET:
            field_dict["block_sizes"] = block_sizes
        if tol is not UNSET:
            field_dict["tol"] = tol

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.complex_matrix import ComplexMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        d = dict(src_dict)
        def _parse_eigenvalues(data: object) -> BinaryArray | ComplexVector | list[float]:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_0 = ComplexVector.from_dict(data)



                return componentsschemas_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_1 = BinaryArray.from_dict(data)



                return componentsschemas_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            componentsschemas_vector_input_type_2 = cast(list[float], data)

            return componentsschemas_vector_input_type_2

        eigenvalues = _parse_eigenvalues(d.pop("eigenvalues"))


        def _parse_eigenvectors(data: object) -> BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | SparseMatrixInput:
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

        eigenvectors = _parse_eigenvectors(d.pop("eigenvectors"))


        def _parse_block_sizes(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                block_sizes_type_0 = cast(list[int], data)

                return block_sizes_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        block_sizes = _parse_block_sizes(d.pop("block_sizes", UNSET))


        tol = d.pop("tol", UNSET)

        predict_request = cls(
            eigenvalues=eigenvalues,
            eigenvectors=eigenvectors,
            block_sizes=block_sizes,
            tol=tol,
        )

        return predict_request

