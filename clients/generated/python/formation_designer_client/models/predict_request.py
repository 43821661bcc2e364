from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.binary_matrix import BinaryMatrix
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.dense_matrix_input import DenseMatrixInput
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="PredictRequest")



@_attrs_define
class PredictRequest:
    """ Predict the communication graph of M = V J V⁻¹ without computing a gain (Theorem 2).

        Attributes:
            eigenvalues (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re,
                im}, or the binary form.
            eigenvectors (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real
                numbers, or an object tagged by `format` (dense, coo, binary).
            block_sizes (list[int] | None | Unset): Jordan block sizes summing to n (default all 1).
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
     """

    eigenvalues: BinaryVector | ComplexVectorInput | list[float]
    eigenvectors: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    block_sizes: list[int] | None | Unset = UNSET
    tol: float | Unset = 1e-09





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        eigenvalues: dict[str, Any] | list[float]
        if isinstance(self.eigenvalues, list):
            eigenvalues = self.eigenvalues


        elif isinstance(self.eigenvalues, ComplexVectorInput):
            eigenvalues = self.eigenvalues.to_dict()
        else:
            eigenvalues = self.eigenvalues.to_dict()


        eigenvectors: dict[str, Any] | list[list[float]]
        if isinstance(self.eigenvectors, list):
            eigenvectors = []
            for componentsschemas_matrix_input_type_0_item_data in self.eigenvectors:
                componentsschemas_matrix_input_type_0_item = componentsschemas_matrix_input_type_0_item_data


                eigenvectors.append(componentsschemas_matrix_input_type_0_item)


        elif isinstance(self.eigenvectors, DenseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, SparseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        else:
            eigenvectors = self.eigenvectors.to_dict()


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
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        d = dict(src_dict)
        def _parse_eigenvalues(data: object) -> BinaryVector | ComplexVectorInput | list[float]:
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

        eigenvalues = _parse_eigenvalues(d.pop("eigenvalues"))


        def _parse_eigenvectors(data: object) -> BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput:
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

