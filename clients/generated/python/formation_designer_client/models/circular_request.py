from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.circular_request_encoding import CircularRequestEncoding
from ..models.circular_request_output import CircularRequestOutput
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.diagonal_agents import DiagonalAgents
  from ..models.matrix_agents import MatrixAgents
  from ..models.simulate_options import SimulateOptions





T = TypeVar("T", bound="CircularRequest")



@_attrs_define
class CircularRequest:
    """ Problem 3: circle around a common centre at rate b, keeping the formation.

        Attributes:
            agents (DiagonalAgents | MatrixAgents): The agents: ``{kind: diagonal, a, b}`` or ``{kind: matrix, A, B}`` (full
                matrices).
            formation (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im},
                or the binary form.
            rate (float): Angular rate b ≠ 0: counter-clockwise for b > 0.
            eigenvalues (BinaryVector | ComplexVectorInput | list[float] | None | Unset): The followers' eigenvalues, or all
                of them starting 0, j·rate. Default −1.
            encoding (CircularRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re, im}.
                `base64`: arrays in the binary form {dtype, shape, base64}. Default: CircularRequestEncoding.JSON.
            output (CircularRequestOutput | Unset): Matrix form of the answer: `auto` (dense for dense designs, coo for
                structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo). Default:
                CircularRequestOutput.AUTO.
            render (Literal['svg'] | None | Unset): `svg` adds `svg.graph` (and `svg.trajectory` with `simulate`) to the
                answer: pictures drawn by designer.plot.
            simulate (None | SimulateOptions | Unset): Also simulate the design and return `trajectory`.
            target (bool | Unset): Encircle a static target: it is appended as agent n (a = 0, b = 1, f = 0) and made the
                root; its position is the last entry of simulate.x0. Default: False.
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
     """

    agents: DiagonalAgents | MatrixAgents
    formation: BinaryVector | ComplexVectorInput | list[float]
    rate: float
    eigenvalues: BinaryVector | ComplexVectorInput | list[float] | None | Unset = UNSET
    encoding: CircularRequestEncoding | Unset = CircularRequestEncoding.JSON
    output: CircularRequestOutput | Unset = CircularRequestOutput.AUTO
    render: Literal['svg'] | None | Unset = UNSET
    simulate: None | SimulateOptions | Unset = UNSET
    target: bool | Unset = False
    tol: float | Unset = 1e-09





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
        agents: dict[str, Any]
        if isinstance(self.agents, DiagonalAgents):
            agents = self.agents.to_dict()
        else:
            agents = self.agents.to_dict()


        formation: dict[str, Any] | list[float]
        if isinstance(self.formation, list):
            formation = self.formation


        elif isinstance(self.formation, ComplexVectorInput):
            formation = self.formation.to_dict()
        else:
            formation = self.formation.to_dict()


        rate = self.rate

        eigenvalues: dict[str, Any] | list[float] | None | Unset
        if isinstance(self.eigenvalues, Unset):
            eigenvalues = UNSET
        elif isinstance(self.eigenvalues, list):
            eigenvalues = self.eigenvalues


        elif isinstance(self.eigenvalues, ComplexVectorInput):
            eigenvalues = self.eigenvalues.to_dict()
        elif isinstance(self.eigenvalues, BinaryVector):
            eigenvalues = self.eigenvalues.to_dict()
        else:
            eigenvalues = self.eigenvalues

        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        output: str | Unset = UNSET
        if not isinstance(self.output, Unset):
            output = self.output.value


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

        target = self.target

        tol = self.tol


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "agents": agents,
            "formation": formation,
            "rate": rate,
        })
        if eigenvalues is not UNSET:
            field_dict["eigenvalues"] = eigenvalues
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if output is not UNSET:
            field_dict["output"] = output
        if render is not UNSET:
            field_dict["render"] = render
        if simulate is not UNSET:
            field_dict["simulate"] = simulate
        if target is not UNSET:
            field_dict["target"] = target
        if tol is not UNSET:
            field_dict["tol"] = tol

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.simulate_options import SimulateOptions # noqa: PLC0415
        d = dict(src_dict)
        def _parse_agents(data: object) -> DiagonalAgents | MatrixAgents:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_agents_input_type_0 = DiagonalAgents.from_dict(data)



                return componentsschemas_agents_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_agents_input_type_1 = MatrixAgents.from_dict(data)



            return componentsschemas_agents_input_type_1

        agents = _parse_agents(d.pop("agents"))


        def _parse_formation(data: object) -> BinaryVector | ComplexVectorInput | list[float]:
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

        formation = _parse_formation(d.pop("formation"))


        rate = d.pop("rate")

        def _parse_eigenvalues(data: object) -> BinaryVector | ComplexVectorInput | list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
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
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_2 = BinaryVector.from_dict(data)



                return componentsschemas_vector_input_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryVector | ComplexVectorInput | list[float] | None | Unset, data)

        eigenvalues = _parse_eigenvalues(d.pop("eigenvalues", UNSET))


        _encoding = d.pop("encoding", UNSET)
        encoding: CircularRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = CircularRequestEncoding(_encoding)




        _output = d.pop("output", UNSET)
        output: CircularRequestOutput | Unset
        if isinstance(_output,  Unset):
            output = UNSET
        else:
            output = CircularRequestOutput(_output)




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


        target = d.pop("target", UNSET)

        tol = d.pop("tol", UNSET)

        circular_request = cls(
            agents=agents,
            formation=formation,
            rate=rate,
            eigenvalues=eigenvalues,
            encoding=encoding,
            output=output,
            render=render,
            simulate=simulate,
            target=target,
            tol=tol,
        )

        return circular_request

