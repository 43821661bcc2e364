from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.team_model_kind import TeamModelKind
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.complex_matrix import ComplexMatrix
  from ..models.complex_vector import ComplexVector
  from ..models.dense_matrix import DenseMatrix
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="TeamModel")



@_attrs_define
class TeamModel:
    """ One agent model: ``ẋ = A x + B u``, position ``y = C x``.

        Attributes:
            kind (TeamModelKind): first_order: the paper's ẋ = a x + b u; double_integrator: ṗ = v, v̇ = −damping·v +
                gain·u; integrator_chain: `order` integrators in series, the last damped; matrices: any (A, B, C).
            A (BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | None | SparseMatrixInput | Unset): matrices:
                the state matrix (n×n).
            B (BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | None | SparseMatrixInput | Unset): matrices:
                the input matrix (n×m).
            c (BinaryArray | ComplexVector | list[float] | None | Unset): matrices: the position row (n).
            a (float | None | Unset): first_order: the drift a.
            b (float | None | Unset): first_order: the input gain b ≠ 0.
            damping (float | None | Unset): Linear drag d ≥ 0.
            gain (float | None | Unset): double_integrator: the input gain (1/mass).
            name (None | str | Unset): What the agent is (tables, errors).
            order (int | None | Unset): integrator_chain: the order.
     """

    kind: TeamModelKind
    A: BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | None | SparseMatrixInput | Unset = UNSET
    B: BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | None | SparseMatrixInput | Unset = UNSET
    c: BinaryArray | ComplexVector | list[float] | None | Unset = UNSET
    a: float | None | Unset = UNSET
    b: float | None | Unset = UNSET
    damping: float | None | Unset = UNSET
    gain: float | None | Unset = UNSET
    name: None | str | Unset = UNSET
    order: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.complex_matrix import ComplexMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        kind = self.kind.value

        A: dict[str, Any] | list[list[float]] | None | Unset
        if isinstance(self.A, Unset):
            A = UNSET
        elif isinstance(self.A, ComplexMatrix):
            A = self.A.to_dict()
        elif isinstance(self.A, DenseMatrix):
            A = self.A.to_dict()
        elif isinstance(self.A, SparseMatrixInput):
            A = self.A.to_dict()
        elif isinstance(self.A, BinaryArray):
            A = self.A.to_dict()
        elif isinstance(self.A, list):
            A = []
            for componentsschemas_matrix_input_type_4_item_data in self.A:
                componentsschemas_matrix_input_type_4_item = componentsschemas_matrix_input_type_4_item_data


                A.append(componentsschemas_matrix_input_type_4_item)


        else:
            A = self.A

        B: dict[str, Any] | list[list[float]] | None | Unset
        if isinstance(self.B, Unset):
            B = UNSET
        elif isinstance(self.B, ComplexMatrix):
            B = self.B.to_dict()
        elif isinstance(self.B, DenseMatrix):
            B = self.B.to_dict()
        elif isinstance(self.B, SparseMatrixInput):
            B = self.B.to_dict()
        elif isinstance(self.B, BinaryArray):
            B = self.B.to_dict()
        elif isinstance(self.B, list):
            B = []
            for componentsschemas_matrix_input_type_4_item_data in self.B:
                componentsschemas_matrix_input_type_4_item = componentsschemas_matrix_input_type_4_item_data


                B.append(componentsschemas_matrix_input_type_4_item)


        else:
            B = self.B

        c: dict[str, Any] | list[float] | None | Unset
        if isinstance(self.c, Unset):
            c = UNSET
        elif isinstance(self.c, ComplexVector):
            c = self.c.to_dict()
        elif isinstance(self.c, BinaryArray):
            c = self.c.to_dict()
        elif isinstance(self.c, list):
            c = self.c


        else:
            c = self.c

        a: float | None | Unset
        if isinstance(self.a, Unset):
            a = UNSET
        else:
            a = self.a

        b: float | None | Unset
        if isinstance(self.b, Unset):
            b = UNSET
        else:
            b = self.b

        damping: float | None | Unset
        if isinstance(self.damping, Unset):
            damping = UNSET
        else:
            damping = self.damping

        gain: float | None | Unset
        if isinstance(self.gain, Unset):
            gain = UNSET
        else:
            gain = self.gain

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        order: int | None | Unset
        if isinstance(self.order, Unset):
            order = UNSET
        else:
            order = self.order


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "kind": kind,
        })
        if A is not UNSET:
            field_dict["A"] = A
        if B is not UNSET:
            field_dict["B"] = B
        if c is not UNSET:
            field_dict["C"] = c
        if a is not UNSET:
            field_dict["a"] = a
        if b is not UNSET:
            field_dict["b"] = b
        if damping is not UNSET:
            field_dict["damping"] = damping
        if gain is not UNSET:
            field_dict["gain"] = gain
        if name is not UNSET:
            field_dict["name"] = name
        if order is not UNSET:
            field_dict["order"] = order

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.complex_matrix import ComplexMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        d = dict(src_dict)
        kind = TeamModelKind(d.pop("kind"))




        def _parse_A(data: object) -> BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | None | SparseMatrixInput | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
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
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_matrix_input_type_4 = []
                _componentsschemas_matrix_input_type_4 = data
                for componentsschemas_matrix_input_type_4_item_data in (_componentsschemas_matrix_input_type_4):
                    componentsschemas_matrix_input_type_4_item = cast(list[float], componentsschemas_matrix_input_type_4_item_data)

                    componentsschemas_matrix_input_type_4.append(componentsschemas_matrix_input_type_4_item)

                return componentsschemas_matrix_input_type_4
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | None | SparseMatrixInput | Unset, data)

        A = _parse_A(d.pop("A", UNSET))


        def _parse_B(data: object) -> BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | None | SparseMatrixInput | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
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
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_matrix_input_type_4 = []
                _componentsschemas_matrix_input_type_4 = data
                for componentsschemas_matrix_input_type_4_item_data in (_componentsschemas_matrix_input_type_4):
                    componentsschemas_matrix_input_type_4_item = cast(list[float], componentsschemas_matrix_input_type_4_item_data)

                    componentsschemas_matrix_input_type_4.append(componentsschemas_matrix_input_type_4_item)

                return componentsschemas_matrix_input_type_4
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryArray | ComplexMatrix | DenseMatrix | list[list[float]] | None | SparseMatrixInput | Unset, data)

        B = _parse_B(d.pop("B", UNSET))


        def _parse_c(data: object) -> BinaryArray | ComplexVector | list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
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
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_vector_input_type_2 = cast(list[float], data)

                return componentsschemas_vector_input_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryArray | ComplexVector | list[float] | None | Unset, data)

        c = _parse_c(d.pop("C", UNSET))


        def _parse_a(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        a = _parse_a(d.pop("a", UNSET))


        def _parse_b(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        b = _parse_b(d.pop("b", UNSET))


        def _parse_damping(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        damping = _parse_damping(d.pop("damping", UNSET))


        def _parse_gain(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        gain = _parse_gain(d.pop("gain", UNSET))


        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))


        def _parse_order(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        order = _parse_order(d.pop("order", UNSET))


        team_model = cls(
            kind=kind,
            A=A,
            B=B,
            c=c,
            a=a,
            b=b,
            damping=damping,
            gain=gain,
            name=name,
            order=order,
        )

        return team_model

