from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.assign_request_encoding import AssignRequestEncoding
from ..models.assign_request_output import AssignRequestOutput
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_matrix import BinaryMatrix
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.dense_matrix_input import DenseMatrixInput
  from ..models.simulate_options import SimulateOptions
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="AssignRequest")



@_attrs_define
class AssignRequest:
    """ Find F with (A + B F) V = V J for the given eigenvalues, eigenvectors and Jordan blocks.

        Attributes:
            a (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real numbers, or
                an object tagged by `format` (dense, coo, binary).
            b (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real numbers, or
                an object tagged by `format` (dense, coo, binary).
            eigenvalues (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re,
                im}, or the binary form.
            eigenvectors (BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput): A matrix: rows of real
                numbers, or an object tagged by `format` (dense, coo, binary).
            block_sizes (list[int] | None | Unset): Jordan block sizes summing to n (default all 1); inside a block the
                columns form a chain (M − λI) v_j = v_{j−1}.
            encoding (AssignRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re, im}.
                `base64`: arrays in the binary form {dtype, shape, base64}. Default: AssignRequestEncoding.JSON.
            output (AssignRequestOutput | Unset): Matrix form of the answer: `auto` (dense for dense designs, coo for
                structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo). Default:
                AssignRequestOutput.AUTO.
            project (bool | Unset): Replace non-achievable columns by the closest achievable vectors (Andry–Shapiro–Chung)
                instead of failing with not_achievable. Default: False.
            render (Literal['svg'] | None | Unset): `svg` adds `svg.graph` (and `svg.trajectory` with `simulate`) to the
                answer: pictures drawn by designer.plot.
            simulate (None | SimulateOptions | Unset): Also simulate the design and return `trajectory`.
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
     """

    a: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    b: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    eigenvalues: BinaryVector | ComplexVectorInput | list[float]
    eigenvectors: BinaryMatrix | DenseMatrixInput | list[list[float]] | SparseMatrixInput
    block_sizes: list[int] | None | Unset = UNSET
    encoding: AssignRequestEncoding | Unset = AssignRequestEncoding.JSON
    output: AssignRequestOutput | Unset = AssignRequestOutput.AUTO
    project: bool | Unset = False
    render: Literal['svg'] | None | Unset = UNSET
    simulate: None | SimulateOptions | Unset = UNSET
    tol: float | Unset = 1e-09





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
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

        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        output: str | Unset = UNSET
        if not isinstance(self.output, Unset):
            output = self.output.value


        project = self.project

        render: Literal['svg'] | None | Unset
        if isinstance(self.render, Unset):
            render = UNSET
        else:
            render = self.render

        simulate: dict[str, Any] | None | Unset
        if isinstance(self.simulate, Unset):
            simulate = UNSET
        elif isinstance(self.simulate, SimulateOptions):
            simulate = self.simulate.to_dict()
        else:
            simulate = self.simulate

        tol = self.tol


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "A": a,
            "B": b,
            "eigenvalues": eigenvalues,
            "eigenvectors": eigenvectors,
        })
        if block_sizes is not UNSET:
            field_dict["block_sizes"] = block_sizes
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if output is not UNSET:
            field_dict["output"] = output
        if project is not UNSET:
            field_dict["project"] = project
        if render is not UNSET:
            field_dict["render"] = render
        if simulate is not UNSET:
            field_dict["simulate"] = simulate
        if tol is not UNSET:
            field_dict["tol"] = tol

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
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


        _encoding = d.pop("encoding", UNSET)
        encoding: AssignRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = AssignRequestEncoding(_encoding)




        _output = d.pop("output", UNSET)
        output: AssignRequestOutput | Unset
        if isinstance(_output,  Unset):
            output = UNSET
        else:
            output = AssignRequestOutput(_output)




        project = d.pop("project", UNSET)

        def _parse_render(data: object) -> Literal['svg'] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            render_type_0 = cast(Literal['svg'] , data)
            if render_type_0 != 'svg':
                raise ValueError(f"render_type_0 must match const 'svg', got '{render_type_0}'")
            return render_type_0
            return cast(Literal['svg'] | None | Unset, data)

        render = _parse_render(d.pop("render", UNSET))


        def _parse_simulate(data: object) -> None | SimulateOptions | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                simulate_type_0 = SimulateOptions.from_dict(data)



                return simulate_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SimulateOptions | Unset, data)

        simulate = _parse_simulate(d.pop("simulate", UNSET))


        tol = d.pop("tol", UNSET)

        assign_request = cls(
            a=a,
            b=b,
            eigenvalues=eigenvalues,
            eigenvectors=eigenvectors,
            block_sizes=block_sizes,
            encoding=encoding,
            output=output,
            project=project,
            render=render,
            simulate=simulate,
            tol=tol,
        )

        return assign_request

