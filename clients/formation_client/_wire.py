"""The service's wire conventions, written for the client side (numpy ↔ JSON).

Independent of :mod:`service.wire` on purpose: a remote tool installs this
package without the service.  The conventions (issue 6, the OpenAPI
document's description):

* a complex array is ``{"re": [...], "im": [...]}``; a real one may be a plain
  (nested) list, a scalar a plain number;
* a sparse matrix is ``{"format": "coo", "shape", "row", "col", "re", "im"}``,
  a dense one ``{"format": "dense", "re", "im"}``;
* any array may travel in the binary form ``{"dtype", "shape", "base64"}``
  (little-endian, C order), decoded with :func:`numpy.frombuffer`.

Requests use the binary form for arrays with at least ``threshold`` numbers
(about 40 characters of JSON text per complex number against 16 bytes).
"""

from __future__ import annotations

import base64
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import scipy.sparse as sp

__all__ = [
    "DEFAULT_BINARY_THRESHOLD",
    "encode_array",
    "encode_matrix",
    "encode_scalar",
    "encode_ints",
    "decode_array",
    "decode_matrix",
    "decode_tree",
    "is_wire_array",
]

#: arrays with at least this many numbers are sent in the binary form
DEFAULT_BINARY_THRESHOLD = 4096

_DTYPES = {"float64": "<f8", "complex128": "<c16", "int64": "<i8"}


# --------------------------------------------------------------------------- encoding


def _binary(arr: np.ndarray, dtype: str, *, matrix: bool = False) -> dict[str, Any]:
    data = np.ascontiguousarray(arr, dtype=_DTYPES[dtype]).tobytes()
    return {
        **({"format": "binary"} if matrix else {}),
        "dtype": dtype,
        "shape": [int(s) for s in arr.shape],
        "base64": base64.b64encode(data).decode("ascii"),
    }


def _numeric(value: Any, name: str) -> np.ndarray:
    arr = np.asarray(value)
    if arr.dtype.kind not in "biufc":
        raise TypeError(
            f"{name}: expected numbers (a number, a list or a numpy array), got "
            f"{type(value).__name__} of dtype {arr.dtype}."
        )
    if arr.dtype.kind == "b":
        arr = arr.astype(np.float64)
    return arr


def encode_array(
    value: Any, name: str = "value", *, threshold: int = DEFAULT_BINARY_THRESHOLD
) -> Any:
    """A real or complex number / vector / dense matrix in its wire form.

    Real arrays become plain nested lists, complex ones ``{"re", "im"}``; an
    array with at least ``threshold`` numbers is sent as binary (float64 or
    complex128).  Scalars are plain numbers or ``{"re", "im"}``.
    """
    if sp.issparse(value):
        return encode_matrix(value, name, threshold=threshold)
    arr = _numeric(value, name)
    if arr.ndim == 0:
        return encode_scalar(arr.item(), name)
    # a matrix's object forms carry their `format` (the document's discriminator)
    tag = {"format": "dense"} if arr.ndim == 2 else {}
    if np.iscomplexobj(arr):
        if arr.size >= threshold:
            return _binary(arr, "complex128", matrix=arr.ndim == 2)
        return {**tag, "re": arr.real.tolist(), "im": arr.imag.tolist()}
    arr = arr.astype(np.float64, copy=False)
    if arr.size >= threshold:
        return _binary(arr, "float64", matrix=arr.ndim == 2)
    return arr.tolist()


def encode_scalar(value: Any, name: str = "value") -> Any:
    """A number: plain when real, ``{"re", "im"}`` when complex."""
    if isinstance(value, bool) or not isinstance(value, int | float | complex | np.number):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}.")
    z = complex(value)
    if isinstance(value, complex | np.complexfloating):
        return {"re": z.real, "im": z.imag}
    return z.real


def encode_matrix(
    value: Any, name: str = "value", *, threshold: int = DEFAULT_BINARY_THRESHOLD
) -> Any:
    """A dense matrix as :func:`encode_array`; a scipy.sparse matrix as ``coo``."""
    if not sp.issparse(value):
        return encode_array(value, name, threshold=threshold)
    coo = sp.coo_array(value)
    coo.sum_duplicates()
    data = np.asarray(coo.data)
    re = np.ascontiguousarray(data.real, dtype=np.float64)
    im = np.ascontiguousarray(data.imag if np.iscomplexobj(data) else np.zeros_like(re))
    big = data.size >= threshold

    def ints(a: np.ndarray) -> Any:
        return _binary(a, "int64") if big else np.asarray(a, dtype=np.int64).tolist()

    def reals(a: np.ndarray) -> Any:
        return _binary(a, "float64") if big else a.tolist()

    return {
        "format": "coo",
        "shape": [int(coo.shape[0]), int(coo.shape[1])],
        "row": ints(coo.row),
        "col": ints(coo.col),
        "re": reals(re),
        "im": reals(im),
    }


def encode_ints(value: Any, name: str = "value") -> list[Any]:
    """A (nested) list of integers (block sizes, groups, leaders)."""
    arr = np.asarray(value)
    if arr.dtype.kind == "O":  # ragged: groups of different sizes
        return [encode_ints(v, name) for v in value]
    if arr.dtype.kind not in "iu" and not (arr.dtype.kind == "f" and np.all(arr == np.round(arr))):
        raise TypeError(f"{name}: expected integers, got dtype {arr.dtype}.")
    out = arr.astype(np.int64).tolist()
    return out if isinstance(out, list) else [out]


# --------------------------------------------------------------------------- decoding


def is_wire_array(value: Any) -> bool:
    """Whether ``value`` is one of the wire forms of an array (not a plain list)."""
    if not isinstance(value, Mapping):
        return False
    if "base64" in value and "dtype" in value and "shape" in value:
        return True
    if value.get("format") in ("dense", "coo"):
        return True
    return set(value) == {"re", "im"}


def _from_binary(value: Mapping[str, Any]) -> np.ndarray:
    dtype = np.dtype(_DTYPES[value["dtype"]])
    shape = [int(s) for s in value["shape"]]
    buf = base64.b64decode(value["base64"])
    if len(buf) != math.prod(shape) * dtype.itemsize:
        raise ValueError(
            f"binary array of shape {shape} ({value['dtype']}) has {len(buf)} bytes, "
            f"expected {math.prod(shape) * dtype.itemsize}."
        )
    arr = np.frombuffer(buf, dtype=dtype).reshape(shape)
    return arr.astype(dtype.newbyteorder("="))  # a writable, native-order copy


def _maybe_real(arr: np.ndarray) -> np.ndarray:
    """Complex arrays with an exactly zero imaginary part come back real."""
    if np.iscomplexobj(arr) and not np.any(arr.imag):
        return np.ascontiguousarray(arr.real)
    return arr


def decode_array(value: Any) -> np.ndarray:
    """Any dense wire array (plain list, ``{re, im}``, ``format: dense``, binary) → ndarray.

    Complex data whose imaginary part is exactly zero is returned real; an
    array that is already decoded is returned as it is.
    """
    if isinstance(value, np.ndarray):
        return value
    if isinstance(value, Mapping):
        if "base64" in value:
            return _maybe_real(_from_binary(value))
        if value.get("format") == "coo":
            raise ValueError("a sparse (coo) matrix where a dense array was expected.")
        re = np.asarray(_plain(value["re"]), dtype=np.float64)
        im_value = value.get("im")
        if im_value is None:
            return re
        im = np.asarray(_plain(im_value), dtype=np.float64)
        return _maybe_real(re + 1j * im)
    return np.asarray(value, dtype=np.float64)


def _plain(value: Any) -> Any:
    """A coo component: a list or the binary form."""
    if isinstance(value, Mapping):
        return _from_binary(value)
    return value


def decode_matrix(value: Any) -> np.ndarray | sp.csr_array:
    """A wire matrix → dense ndarray, or ``scipy.sparse.csr_array`` for ``coo``."""
    if sp.issparse(value):
        return sp.csr_array(value)
    if isinstance(value, Mapping) and value.get("format") == "coo":
        rows, cols = (int(s) for s in value["shape"])
        row = np.asarray(_plain(value["row"]), dtype=np.int64)
        col = np.asarray(_plain(value["col"]), dtype=np.int64)
        data = _maybe_real(
            np.asarray(_plain(value["re"]), dtype=np.float64)
            + 1j * np.asarray(_plain(value.get("im") or np.zeros(row.size)), dtype=np.float64)
        )
        return sp.csr_array((data, (row, col)), shape=(rows, cols))
    return decode_array(value)


def decode_tree(value: Any) -> Any:
    """Decode every wire array inside a JSON document (dicts and lists recursively)."""
    if isinstance(value, Mapping):
        if is_wire_array(value):
            if value.get("format") == "coo":
                return decode_matrix(value)
            if set(value) == {"re", "im"} and not isinstance(value["re"], list | Mapping):
                return complex(value["re"], value["im"])  # a complex scalar
            return decode_array(value)
        return {k: decode_tree(v) for k, v in value.items()}
    if isinstance(value, list):
        return [decode_tree(v) for v in value]
    return value
