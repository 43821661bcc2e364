"""Wire conventions: JSON values ↔ numpy arrays, sparse matrices and graphs.

This module is the only place where the service turns JSON into numbers and
back (ARCHITECTURE: "validation and translation only").  The conventions,
also described in ``docs/service.md`` and in the OpenAPI descriptions:

* A complex array is ``{"re": <nested array>, "im": <nested array>}`` of equal
  shapes; a purely real input may also be a plain nested array (a scalar a
  plain number).  Every complex-typed field of a response uses ``{"re", "im"}``.
* A sparse matrix is ``{"format": "coo", "shape": [rows, cols], "row": [...],
  "col": [...], "re": [...], "im": [...]}`` (duplicates are summed); a dense
  one ``{"format": "dense", "re": [[...]], "im": [[...]]}``.
* The binary form ``{"dtype": "float64" | "complex128" | "int64", "shape":
  [...], "base64": "..."}`` (little-endian, C order) is decoded with
  ``numpy.frombuffer`` and accepted anywhere an array is; responses use it
  when the request says ``"encoding": "base64"``.
* Agents are 0-based; an edge is ``{"source": j, "target": i, "weight":
  {"re", "im"}}``: agent ``i`` uses agent ``j``'s state (``M[i, j] ≠ 0``).

Decoders raise :class:`WireError` (a ``ValueError``), which pydantic turns
into FastAPI's 422 validation body when raised inside a validator.  Encoders
build plain dicts whose large arrays are pre-serialised pieces and whose small
ones are Python lists; :mod:`service.serialise` writes them (:func:`to_chunks`,
:func:`dumps`, re-exported here with :class:`Raw` and :class:`RawParts`).
"""

from __future__ import annotations

import base64
import binascii
import math
from collections.abc import Sequence
from itertools import chain
from typing import Any, Literal

import numpy as np
import orjson
import scipy.sparse as sp

from designer import Graph

from . import serialise
from .serialise import Raw, RawParts, dumps, to_chunks

__all__ = [
    "WireError",
    "Encoding",
    "Output",
    "decode_real",
    "decode_array",
    "decode_matrix",
    "decode_index_array",
    "encode_complex",
    "encode_real",
    "encode_index",
    "encode_matrix",
    "encode_graph",
    "encode_binary",
    "dumps",
    "to_chunks",
    "Raw",
    "RawParts",
    "BINARY_DTYPES",
    "integral",
]

Encoding = Literal["json", "base64"]
Output = Literal["auto", "dense", "sparse"]

#: dtype names of the binary form and their little-endian numpy dtypes
BINARY_DTYPES: dict[str, np.dtype[Any]] = {
    "float64": np.dtype("<f8"),
    "complex128": np.dtype("<c16"),
    "int64": np.dtype("<i8"),
}

#: inputs larger than this in magnitude are refused: their squares would overflow
MAX_MAGNITUDE = 1e150
#: largest coo shape whatever the agent limits say (2**31 rows: a 16 GiB CSR index)
MAX_SHAPE = 2**31 - 1
_B64_CHUNK = 4 * 2**20  # characters per base64 call (a multiple of 4)


class WireError(ValueError):
    """A JSON value does not follow the wire conventions (shape, type, encoding).

    ``code`` is the problem code used when the error reaches a response
    outside validation (``limit_exceeded`` for a refused dense answer).
    """

    def __init__(self, message: str, code: str = "invalid_input") -> None:
        super().__init__(message)
        self.code = code


# --------------------------------------------------------------------------- decoding


def _describe_kind(kind: str) -> str:
    return {
        "U": 'strings (write numbers as JSON numbers, not as text such as "NaN")',
        "S": "strings",
        "b": "booleans",
        "O": "a ragged or mixed array (rows of different lengths, null or objects)",
    }.get(kind, f"values of numpy kind {kind!r}")


def _numeric(value: Any, name: str) -> np.ndarray:
    """A finite float64 array from a number, a nested list or a pre-decoded array."""
    if _short_floats(value):
        return np.array(value)  # what the general path makes of it, without its checks
    if isinstance(value, np.ndarray):
        arr = value
    elif isinstance(value, bool):
        raise WireError(f"{name}: expected a number, got a boolean.")
    elif isinstance(value, int | float):
        arr = np.asarray(float(value))
    elif isinstance(value, list):
        try:
            arr = np.asarray(value)
        except (ValueError, TypeError):
            # numpy's own words ("inhomogeneous shape after 1 dimensions") name no field
            raise WireError(
                f"{name}: not a rectangular array of numbers: {_ragged(value)}"
            ) from None
        if arr.dtype.kind in "iuf" and _has_boolean(value, arr.ndim):
            # numpy reads true as 1 and false as 0 next to numbers: refused, not converted
            raise WireError(f"{name}: expected numbers, got a boolean entry (true or false).")
    else:
        raise WireError(
            f"{name}: expected a number or a nested array of numbers, got {type(value).__name__}."
        )
    if arr.dtype.kind not in "iuf":
        raise WireError(f"{name}: expected numbers, got {_describe_kind(arr.dtype.kind)}.")
    arr = arr.astype(np.float64, copy=False)
    if not (arr.ndim == 1 and arr.size <= _SHORT_LIST and _within_magnitude(value)):
        _check_finite(arr, name)  # numpy's pass, which also names a bad entry
    return arr


#: a flat list up to this long is checked against MAX_MAGNITUDE entry by entry: a few
#: comparisons cost less than numpy's reductions over a handful of numbers
_SHORT_LIST = 32


_FLOAT = {float}


def _short_floats(value: Any) -> bool:
    """A flat list of 1 to ``_SHORT_LIST`` Python floats, each finite and at most
    MAX_MAGNITUDE in modulus (the vectors of a small design, as orjson reads them).

    A sum of at most 32 such numbers is finite, and any NaN or infinity makes it
    not (so ``max``/``min``, which NaN confuses, are asked only of finite numbers):
    a few C-level passes instead of numpy's checks and reductions.
    """
    return (
        type(value) is list
        and 0 < len(value) <= _SHORT_LIST
        and set(map(type, value)) == _FLOAT
        and math.isfinite(sum(value))
        and -MAX_MAGNITUDE <= min(value)
        and max(value) <= MAX_MAGNITUDE
    )


def _within_magnitude(value: Any) -> bool:
    """True for a list of numbers each at most MAX_MAGNITUDE in modulus (NaN and infinities
    give False, as does anything that is not a list: then numpy checks)."""
    return type(value) is list and all(-MAX_MAGNITUDE <= x <= MAX_MAGNITUDE for x in value)


def _ragged(value: list[Any]) -> str:
    """Where a nested list stops being rectangular, in the request's own terms."""
    lengths = [len(row) if isinstance(row, list) else None for row in value]
    kind = {True: "a list", False: "a number"}
    i = next((k for k, n in enumerate(lengths) if (n is None) != (lengths[0] is None)), None)
    if i is not None:
        return (
            f"entry {i} is {kind[lengths[i] is not None]} but entry 0 is "
            f"{kind[lengths[0] is not None]}."
        )
    i = next((k for k, n in enumerate(lengths) if n != lengths[0]), None)
    if i is not None:
        return f"row 0 has {lengths[0]} entries but row {i} has {lengths[i]}; rows must be equal."
    return "rows must hold numbers, all at the same depth."


def integral(value: Any) -> Any:
    """A JSON integer written with a fraction part (``2.0``) as the int it is; else as is."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def _has_boolean(value: list[Any], ndim: int) -> bool:
    """Whether a rectangular nested list of numbers (``ndim`` levels) holds a ``bool``.

    One C-level pass over the elements (``bool in map(type, ...)`` compares
    types by identity, no set, no Python loop): about as long as the
    ``numpy.asarray`` that read the list (``benchmarks/bench_wire.py``).
    """
    items: Any = value
    for _ in range(ndim - 1):
        items = chain.from_iterable(items)
    return bool in map(type, items)


def _check_finite(arr: np.ndarray, name: str) -> None:
    """Finite and at most MAX_MAGNITUDE in modulus (O(n), one pass)."""
    if not arr.size:
        return
    magnitude = np.abs(arr)
    if magnitude.max() <= MAX_MAGNITUDE:  # NaN compares False: the common case in two passes
        return
    bad_mask = ~(magnitude <= MAX_MAGNITUDE)
    if bad_mask.any():
        bad = [int(i) for i in np.argwhere(bad_mask)[0]]
        value = arr[tuple(bad)]
        if np.isfinite(value):
            raise WireError(
                f"{name}: value at index {bad} exceeds {MAX_MAGNITUDE:g} in magnitude; "
                "rescale the problem."
            )
        raise WireError(f"{name}: non-finite value at index {bad}; every entry must be finite.")


def _b64decode(text: str, name: str) -> bytearray:
    """Strict base64 decoding, a few MiB at a time (never one long lock-holding call)."""
    out = bytearray()
    try:
        for start in range(0, len(text), _B64_CHUNK):
            out += binascii.a2b_base64(text[start : start + _B64_CHUNK], strict_mode=True)
    except (binascii.Error, ValueError) as err:
        raise WireError(f"{name}: invalid base64 data ({err}).") from err
    return out


def decode_binary(value: dict[str, Any], name: str) -> np.ndarray:
    """``{"dtype", "shape", "base64"}`` → array (little-endian, C order, writable)."""
    dtype_name = value.get("dtype")
    if not isinstance(dtype_name, str) or dtype_name not in BINARY_DTYPES:
        raise WireError(
            f"{name}: binary dtype must be one of {sorted(BINARY_DTYPES)}, got {dtype_name!r}."
        )
    shape = value.get("shape")
    if isinstance(shape, list):
        shape = [integral(s) for s in shape]  # JSON Schema's integers include 3.0
    if (
        not isinstance(shape, list | tuple)
        or len(shape) > 2
        or not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in shape)
    ):
        raise WireError(
            f"{name}: binary shape must be a list of at most 2 non-negative integers, "
            f"got {shape!r}."
        )
    text = value.get("base64")
    if not isinstance(text, str):
        raise WireError(f"{name}: binary form needs a 'base64' string.")
    dtype = BINARY_DTYPES[dtype_name]
    count = math.prod(shape)
    expected = count * dtype.itemsize
    # a cheap length check before decoding anything: 4 characters per 3 bytes
    if len(text) != 4 * ((expected + 2) // 3):
        raise WireError(
            f"{name}: shape {list(shape)} of {dtype_name} needs {expected} bytes "
            f"({4 * ((expected + 2) // 3)} base64 characters), got {len(text)} characters."
        )
    buf = _b64decode(text, name)
    if len(buf) != expected:
        raise WireError(f"{name}: decoded {len(buf)} bytes, expected {expected}.")
    arr = np.frombuffer(buf, dtype=dtype).reshape(shape)
    if dtype.kind in "fc":
        _check_finite(arr, name)
    return arr.astype(dtype.newbyteorder("="), copy=False)


def _real_part(value: Any, name: str) -> np.ndarray:
    if isinstance(value, dict):
        if "base64" in value:
            arr = decode_binary(value, name)
            if arr.dtype.kind == "c":
                raise WireError(f"{name}: expected real numbers, got complex128 binary data.")
            return arr.astype(np.float64, copy=False)
        if value.get("format") == "dense" and "re" in value:
            arr = _complex_pair(value, name)
            if arr.dtype.kind == "c":
                raise WireError(f"{name}: expected real numbers, got a nonzero 'im'.")
            return arr
        raise WireError(
            f"{name}: expected a (nested) array of numbers, {{format: dense, re}} or the binary "
            "form, got an object without either."
        )
    return _numeric(value, name)


def decode_real(value: Any, name: str, *, ndim: int | None = None) -> np.ndarray:
    """A real finite array (nested list, ndarray or float64/int64 binary form)."""
    arr = _real_part(value, name)
    _check_ndim(arr, name, ndim)
    return arr


def _check_ndim(arr: np.ndarray, name: str, ndim: int | None) -> None:
    if ndim is None:
        return
    if arr.ndim != ndim:
        what = {0: "a number", 1: "a vector (1-D array)", 2: "a matrix (2-D array)"}[ndim]
        raise WireError(f"{name}: expected {what}, got an array of shape {list(arr.shape)}.")
    if ndim and arr.size == 0:
        raise WireError(f"{name}: is empty (shape {list(arr.shape)}); give at least one entry.")


def _complex_pair(value: dict[str, Any], name: str) -> np.ndarray:
    if "re" not in value:
        raise WireError(f"{name}: a complex array needs 're' (and 'im').")
    re = _real_part(value["re"], f"{name}.re")
    if "im" not in value and value.get("format") == "dense":
        return re  # a real matrix in the tagged form
    if value.get("im") is None:
        raise WireError(
            f"{name}: a complex array needs 'im' as well as 're'; send a real array as a plain "
            "(nested) list of numbers."
        )
    im = _real_part(value["im"], f"{name}.im")
    if re.shape != im.shape:
        raise WireError(
            f"{name}: 're' has shape {list(re.shape)} but 'im' has shape {list(im.shape)}; "
            "they must be equal."
        )
    if not im.any():
        return re
    return re + 1j * im


def decode_array(value: Any, name: str, *, ndim: int | None = None) -> np.ndarray:
    """A real or complex finite array in any dense wire form.

    Accepts a number or nested list (real), ``{"re", "im"}``, ``{"format":
    "dense", "re", "im"}``, the binary form, or an already decoded ndarray.
    An all-zero imaginary part gives a real array.
    """
    if isinstance(value, dict):
        if "base64" in value:
            arr = decode_binary(value, name)
            if arr.dtype.kind == "i":
                arr = arr.astype(np.float64)
            elif arr.dtype.kind == "c" and not arr.imag.any():
                arr = np.ascontiguousarray(arr.real)
        elif value.get("format") == "coo":
            raise WireError(f"{name}: a sparse (coo) matrix is not accepted here; send it dense.")
        elif "format" in value and value["format"] != "dense":
            raise WireError(f"{name}: unknown format {value['format']!r} (use 'dense' or 'coo').")
        else:
            arr = _complex_pair(value, name)
    elif isinstance(value, np.ndarray) and value.dtype.kind == "c":
        arr = value.astype(np.complex128, copy=False)
        _check_finite(arr, name)
    else:
        arr = _numeric(value, name)
    _check_ndim(arr, name, ndim)
    return arr


def decode_index_array(value: Any, name: str) -> np.ndarray:
    """A 1-D array of non-negative integers (list, ndarray or int64 binary form)."""
    if isinstance(value, dict):
        arr = decode_binary(value, name)
    else:
        arr = _numeric(value, name) if not isinstance(value, np.ndarray) else value
    if arr.dtype.kind == "f":
        if arr.size and not np.all(arr == np.round(arr)):
            raise WireError(f"{name}: indices must be integers.")
    elif arr.dtype.kind not in "iu":
        raise WireError(f"{name}: indices must be integers.")
    # refused before the cast, which would wrap (uint64) or warn and give garbage (float)
    if arr.size and arr.dtype.kind in "fu" and np.abs(arr).max() >= 2**63:
        raise WireError(f"{name}: index {float(np.abs(arr).max()):g} is not below 2**63.")
    arr = arr.astype(np.int64, copy=False)
    if arr.ndim != 1:
        raise WireError(f"{name}: expected a 1-D array of indices, got shape {list(arr.shape)}.")
    if arr.size and arr.min() < 0:
        raise WireError(f"{name}: indices must be non-negative, got {int(arr.min())}.")
    return arr


def decode_sparse(
    value: dict[str, Any], name: str, *, max_size: int, limit: str = "agent"
) -> sp.csr_array:
    """``{"format": "coo", "shape", "row", "col", "re", "im"?}`` → CSR (duplicates summed).

    ``shape`` is checked against ``max_size`` rows and columns (the caller's
    agent limit, named ``limit`` in the message) before anything is built:
    CSR allocates ``rows + 1`` index entries whatever the number of entries,
    so an 80-byte coo object could otherwise ask for gigabytes.  More stored
    entries than the matrix has cells are refused too.
    """
    shape = value.get("shape")
    if isinstance(shape, list):
        shape = [integral(s) for s in shape]  # JSON Schema's integers include 3.0
    if (
        not isinstance(shape, list | tuple)
        or len(shape) != 2
        or not all(isinstance(s, int) and not isinstance(s, bool) and s >= 1 for s in shape)
    ):
        raise WireError(f"{name}: coo 'shape' must be two positive integers, got {shape!r}.")
    if max(shape) > min(max_size, MAX_SHAPE):
        # the numbers of an absurd shape are not echoed in full
        shown = ", ".join(str(s) if s < 10**15 else f"{float(s):.3g}" for s in shape)
        raise WireError(
            f"{name}: coo shape [{shown}] exceeds the {limit} limit of "
            f"{min(max_size, MAX_SHAPE)} agents (rows and columns)."
        )
    for key in ("row", "col", "re"):
        if key not in value:
            raise WireError(f"{name}: coo matrix needs '{key}'.")
    row = decode_index_array(value["row"], f"{name}.row")
    col = decode_index_array(value["col"], f"{name}.col")
    re = decode_real(value["re"], f"{name}.re")
    im = decode_real(value["im"], f"{name}.im") if value.get("im") is not None else None
    lengths = {row.size, col.size, re.size} | ({im.size} if im is not None else set())
    if re.ndim != 1 or (im is not None and im.ndim != 1) or len(lengths) != 1:
        raise WireError(
            f"{name}: coo 'row', 'col', 're' and 'im' must be 1-D of equal length, got "
            f"{row.size}, {col.size}, {re.size}" + (f", {im.size}." if im is not None else ".")
        )
    if row.size > shape[0] * shape[1]:
        raise WireError(
            f"{name}: {row.size} coo entries for a {shape[0]}×{shape[1]} matrix of "
            f"{shape[0] * shape[1]} cells; list each entry once (duplicates are summed, but "
            "more entries than cells is not a sparse matrix)."
        )
    if row.size and (row.max() >= shape[0] or col.max() >= shape[1]):
        raise WireError(
            f"{name}: coo index out of range for shape {list(shape)} "
            f"(largest row {int(row.max())}, largest col {int(col.max())})."
        )
    data: np.ndarray = re if im is None or not im.any() else re + 1j * im
    return sp.csr_array((data, (row, col)), shape=(int(shape[0]), int(shape[1])))


def decode_matrix(
    value: Any,
    name: str,
    *,
    max_size: int,
    sparse: bool = True,
    limit: str = "agent",
) -> np.ndarray | sp.csr_array:
    """A matrix in any wire form; coo gives a CSR array when ``sparse`` is allowed.

    ``max_size`` bounds a coo shape (see :func:`decode_sparse`); dense forms
    are bounded by the body size already.
    """
    if isinstance(value, dict) and value.get("format") == "coo":
        if not sparse:
            raise WireError(f"{name}: a sparse (coo) matrix is not accepted here; send it dense.")
        return decode_sparse(value, name, max_size=max_size, limit=limit)
    return decode_array(value, name, ndim=2)


def wire_loc(
    document: Any, loc: Sequence[str | int], *, missing: bool = False
) -> list[str | int]:
    """An error location as a path through the request body (wire names only).

    pydantic's locations name the union member that was tried (``["agents",
    "diagonal", "a"]`` for the body ``{"agents": {"a": ...}}``) and validator
    steps; a client cannot find those in what it sent.  Segments are kept
    while they lead through the document; a segment that is not there is
    dropped, except the last one of a ``missing`` error (a missing member is
    named by its key).  A model validator's error on a union member
    (``["agents", "diagonal"]``) therefore points at ``["agents"]``.
    """
    out: list[str | int] = []
    current: Any = document
    for i, segment in enumerate(loc):
        if isinstance(current, dict) and isinstance(segment, str) and segment in current:
            current = current[segment]
        elif (
            isinstance(current, list | np.ndarray)
            and isinstance(segment, int)
            and 0 <= segment < len(current)
        ):
            current = current[segment]
        elif missing and i == len(loc) - 1:
            current = None  # a missing member, named by its key
        else:
            continue  # a union member or validator step: not part of the body
        out.append(segment)
    return out


# --------------------------------------------------------------------------- encoding


def encode_binary(arr: np.ndarray, dtype: str) -> dict[str, Any]:
    """The binary form of ``arr`` as ``dtype`` (little-endian, C order)."""
    contiguous = np.ascontiguousarray(arr, dtype=BINARY_DTYPES[dtype])
    data = memoryview(contiguous.reshape(-1).view(np.uint8))  # no copy of the array
    step = 3 * (_B64_CHUNK // 16)  # whole 3-byte groups, about 1 MiB of text per call
    pieces = RawParts([b'"'])
    pieces += [base64.b64encode(data[start : start + step]) for start in range(0, len(data), step)]
    pieces.append(b'"')
    # base64 text needs no JSON escaping: written as it is, in pieces
    return {"dtype": dtype, "shape": list(arr.shape), "base64": pieces}


def encode_complex(arr: Any, encoding: Encoding = "json") -> dict[str, Any]:
    """A complex-typed field: ``{"re", "im"}`` (real or not) or complex128 binary."""
    a = np.asarray(arr)
    if encoding == "base64":
        return encode_binary(a, "complex128")
    if a.ndim == 1 and a.size <= serialise.SMALL_ARRAY:  # a few numbers: lists, fewer numpy calls
        if a.dtype.kind == "c":
            return {"re": a.real.tolist(), "im": a.imag.tolist()}
        return {"re": a.astype(np.float64, copy=False).tolist(), "im": [0.0] * a.size}
    if np.iscomplexobj(a):
        return {"re": serialise.json_numbers(a.real), "im": serialise.json_numbers(a.imag)}
    re = a.astype(np.float64, copy=False)
    return {"re": serialise.json_numbers(re), "im": serialise.json_numbers(np.zeros_like(re))}


def encode_real(arr: Any, encoding: Encoding = "json") -> Any:
    """A real array: a JSON (nested) list, or float64 binary."""
    a = np.asarray(arr, dtype=np.float64)
    return encode_binary(a, "float64") if encoding == "base64" else serialise.json_numbers(a)


def encode_real_tagged(arr: Any, encoding: Encoding = "json") -> dict[str, Any]:
    """A real array as an object tagged by ``format``: ``{format: dense, re}`` or binary.

    Answers use it for real matrices (and stacks of them): client generators cannot
    tell a plain nested list from an object in a union (typescript-fetch reads every
    such answer as the object), but they can read a tag.
    """
    a = np.asarray(arr, dtype=np.float64)
    if encoding == "base64":
        return {"format": "binary", **encode_binary(a, "float64")}
    return {"format": "dense", "re": serialise.json_numbers(a)}


def encode_index(arr: Any, encoding: Encoding = "json") -> Any:
    """An integer array: a JSON list, or int64 binary."""
    a = np.asarray(arr, dtype=np.int64)
    return encode_binary(a, "int64") if encoding == "base64" else serialise.json_numbers(a)


def _coo_parts(
    matrix: np.ndarray | sp.sparray | sp.spmatrix,
) -> tuple[tuple[int, int], np.ndarray, np.ndarray, np.ndarray]:
    """(shape, rows, cols, values) of the stored entries, sorted by row then column.

    A sparse matrix in canonical CSR form (no duplicates, sorted columns) is
    read off its index arrays directly — scipy's CSR → COO conversion checks
    and copies them again, a sixth of a five-agent design's answer; other
    sparse forms are summed into canonical CSR first; a dense array gives
    its nonzeros.
    """
    if sp.issparse(matrix):
        csr = matrix if isinstance(matrix, sp.csr_array | sp.csr_matrix) else sp.csr_array(matrix)
        if not csr.has_canonical_format:
            csr = sp.csr_array(csr, copy=True)
            csr.sum_duplicates()
        indptr = csr.indptr
        counts = indptr[1:] - indptr[:-1]  # numpy.diff's checks cost more at n = 5
        rows = np.arange(csr.shape[0], dtype=np.int64).repeat(counts)
        return (int(csr.shape[0]), int(csr.shape[1])), rows, csr.indices, np.asarray(csr.data)
    dense = np.asarray(matrix)
    rows, cols = np.nonzero(dense)
    return (int(dense.shape[0]), int(dense.shape[1])), rows, cols, dense[rows, cols]


def encode_matrix(
    matrix: np.ndarray | sp.sparray | sp.spmatrix,
    *,
    output: Output = "auto",
    encoding: Encoding = "json",
    max_dense: int | None = None,
) -> dict[str, Any]:
    """A complex-typed matrix as dense (``format: dense`` or binary) or coo.

    ``output="auto"`` keeps the form the designer returned: dense arrays
    dense, scipy sparse arrays coo.  Dense output of a sparse matrix larger
    than ``max_dense`` rows or columns is refused (:class:`WireError`).
    The coo form lists the exact nonzeros, sorted by row then column, so
    dense and sparse answers decode to the same matrix.
    """
    if (
        encoding == "json"
        and output != "dense"
        and type(matrix) in _CSR
        and matrix.nnz <= serialise.SMALL_ARRAY
        and matrix.has_canonical_format
    ):
        return _small_coo(matrix)  # a small design's sparse answer, checked first
    is_sparse = sp.issparse(matrix)
    want_sparse = is_sparse if output == "auto" else output == "sparse"
    if not want_sparse:
        if is_sparse:
            rows, cols = matrix.shape
            if max_dense is not None and max(rows, cols) > max_dense:
                raise WireError(
                    f"a dense answer of shape {[rows, cols]} exceeds the dense limit of "
                    f"{max_dense} agents; ask for output 'sparse'.",
                    code="limit_exceeded",
                )
            dense = matrix.toarray()
        else:
            dense = np.asarray(matrix)
        if encoding == "base64":
            # tagged like the other matrix forms (the document's discriminator)
            return {"format": "binary", **encode_binary(dense, "complex128")}
        return {"format": "dense", **encode_complex(dense)}
    if (
        encoding == "json"
        and isinstance(matrix, sp.csr_array | sp.csr_matrix)
        and matrix.nnz <= serialise.SMALL_ARRAY
        and matrix.has_canonical_format
    ):
        return _small_coo(matrix)
    shape, rows, cols, data = _coo_parts(matrix)
    if np.iscomplexobj(data):
        re, im = data.real, data.imag
    else:
        re, im = data, np.zeros(data.shape)
    return {
        "format": "coo",
        "shape": [shape[0], shape[1]],
        "row": encode_index(rows, encoding),
        "col": encode_index(cols, encoding),
        "re": encode_real(re, encoding),
        "im": encode_real(im, encoding),
    }


_CSR = (sp.csr_array, sp.csr_matrix)


def _small_coo(csr: sp.csr_array | sp.csr_matrix) -> dict[str, Any]:
    """:func:`encode_matrix`'s coo form of a canonical CSR matrix with few entries, from
    Python lists (the same text as the general path's, in a tenth of its numpy calls)."""
    indptr = csr.indptr.tolist()
    rows: list[int] = []
    for i in range(len(indptr) - 1):
        rows += [i] * (indptr[i + 1] - indptr[i])
    data = csr.data
    if data.dtype.kind == "c":
        re, im = data.real.tolist(), data.imag.tolist()
    else:
        re = data.astype(np.float64, copy=False).tolist()
        im = [0.0] * len(re)
    shape = [int(csr.shape[0]), int(csr.shape[1])]
    return {
        "format": "coo",
        "shape": shape,
        "row": rows,
        "col": csr.indices.tolist(),
        "re": re,
        "im": im,
    }


_EDGE_BLOCK = 50_000
#: edge lists up to this long are plain objects (the same text, fewer calls)
_SMALL_EDGES = 64


def _numbers(arr: np.ndarray) -> list[bytes]:
    """Each number of a 1-D array as its JSON text (one orjson call, one split)."""
    text = orjson.dumps(np.ascontiguousarray(arr), option=serialise.NUMPY_OPTS)[1:-1]
    return text.split(b",") if text else []


def _edge_objects(
    sources: np.ndarray, targets: np.ndarray, weights: np.ndarray | None
) -> Raw | RawParts | list[dict[str, Any]]:
    """``[{"source", "target", "weight": {"re", "im"}}, ...]`` without a Python dict per edge.

    The numbers are written by orjson a block at a time and interleaved with
    the fixed text by slice assignment, so that millions of edges cost about
    a second and no single call holds the interpreter lock for long.  Up to
    ``_SMALL_EDGES`` edges are plain dicts instead (the same text once
    written: fewer calls for a small design's answer).
    """
    count = int(sources.size)
    if count == 0:
        return Raw(b"[]")
    if count <= _SMALL_EDGES:  # a few edges: plain objects, written by to_chunks' one call
        s, t = sources.tolist(), targets.tolist()
        if weights is None:
            return [{"source": a, "target": b} for a, b in zip(s, t, strict=True)]
        re, im = weights.real.tolist(), weights.imag.tolist()
        return [
            {"source": a, "target": b, "weight": {"re": x, "im": y}}
            for a, b, x, y in zip(s, t, re, im, strict=True)
        ]
    if weights is None:
        fixed = [b'{"source":', b',"target":', b"},"]
        columns = [sources, targets]
    else:
        fixed = [b'{"source":', b',"target":', b',"weight":{"re":', b',"im":', b"}},"]
        columns = [sources, targets, weights.real, weights.imag]
    width = 2 * len(columns) + 1
    blocks = RawParts([b"["])
    for start in range(0, count, _EDGE_BLOCK):
        stop = min(count, start + _EDGE_BLOCK)
        size = stop - start
        pieces: list[bytes] = [b""] * (width * size)
        for k, text in enumerate(fixed):
            pieces[2 * k :: width] = [text] * size
        for k, column in enumerate(columns):
            pieces[2 * k + 1 :: width] = _numbers(column[start:stop])
        blocks.append(b"".join(pieces))
    blocks[-1] = blocks[-1][:-1]  # no comma after the last edge
    blocks.append(b"]")
    return blocks


def encode_graph(graph: Graph) -> dict[str, Any]:
    """The communication graph: edges with weights, roots, kind, communication edges."""
    weights = np.asarray(graph.weights, dtype=np.complex128)
    return {
        "n": int(graph.n),
        "edges": _edge_objects(graph.sources, graph.targets, weights),
        "roots": [int(r) for r in graph.roots],
        "has_spanning_tree": bool(graph.has_spanning_tree),
        "rooted_count": int(graph.rooted_count),
        "source_components": [
            [int(i) for i in comp] for comp in getattr(graph, "source_components", ())
        ],
        "kind": str(graph.kind),
        "communication_edges": _edge_objects(
            graph.communication_sources, graph.communication_targets, None
        ),
        "tolerance": float(graph.tolerance),
    }


def pairs_to_array(pairs: Sequence[Any]) -> np.ndarray:
    """Edge pairs ``(source, target)`` as an ``(k, 2)`` int array."""
    return np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
