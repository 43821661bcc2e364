from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.simulate_options_method import SimulateOptionsMethod
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput





T = TypeVar("T", bound="SimulateOptions")



@_attrs_define
class SimulateOptions:
    """ Simulate the design from ``x0`` on the grid ``linspace(0, t_final, samples)``.

        Attributes:
            t_final (float): Final time (the grid starts at 0).
            x0 (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im}, or the
                binary form.
            method (SimulateOptionsMethod | Unset): How to compute the states: `auto` picks the exact closed form (star,
                cycle) or modal solution, expm_multiply for sparse loops. Whether `star`, `cycle` or `modal` applies depends on
                the design (docs/service.md, cross-field rules); a team design takes `auto` or `expm_multiply`. Default:
                SimulateOptionsMethod.AUTO.
            samples (int | Unset): Number of sample times, end points included. At most the server's FORMATION_MAX_SAMPLES
                (default 10000), and samples × agents at most FORMATION_MAX_TRAJECTORY_VALUES (default 5000000): above either, a
                422 `limit_exceeded` before anything is designed. The limits are settings of the deployment, so the schema
                states no maximum. Default: 201.
     """

    t_final: float
    x0: BinaryVector | ComplexVectorInput | list[float]
    method: SimulateOptionsMethod | Unset = SimulateOptionsMethod.AUTO
    samples: int | Unset = 201





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        t_final = self.t_final

        x0: dict[str, Any] | list[float]
        if isinstance(self.x0, list):
            x0 = self.x0


        elif isinstance(self.x0, ComplexVectorInput):
            x0 = self.x0.to_dict()
        else:
            x0 = self.x0.to_dict()


        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method.value


        samples = self.samples


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "t_final": t_final,
            "x0": x0,
        })
        if method is not UNSET:
            field_dict["method"] = method
        if samples is not UNSET:
            field_dict["samples"] = samples

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        d = dict(src_dict)
        t_final = d.pop("t_final")

        def _parse_x0(data: object) -> BinaryVector | ComplexVectorInput | list[float]:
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

        x0 = _parse_x0(d.pop("x0"))


        _method = d.pop("method", UNSET)
        method: SimulateOptionsMethod | Unset
        if isinstance(_method,  Unset):
            method = UNSET
        else:
            method = SimulateOptionsMethod(_method)




        samples = d.pop("samples", UNSET)

        simulate_options = cls(
            t_final=t_final,
            x0=x0,
            method=method,
            samples=samples,
        )

        return simulate_options

