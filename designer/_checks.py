"""Input checks shared by the designer's public functions (private)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp

from .errors import InvalidInputError

__all__ = [
    "dense",
    "is_sparse",
    "is_integer",
    "as_count",
    "as_matrix",
    "as_vector",
    "as_block_sizes",
    "is_diagonal",
    "as_tolerance",
    "as_positive",
    "as_eigenvalue",
    "all_finite",
]

#: from this many entries :func:`all_finite` tries one sum before a boolean array
_SUM_CHECK_MIN = 4096


def all_finite(x: np.ndarray) -> bool:
    """``np.isfinite(x).all()`` of a float or complex array, cheaper when it is large.

    A sum that contains inf or NaN is inf or NaN (no finite value cancels them),
    so a finite sum of all entries proves them finite without a boolean copy of
    the array; a sum that overflows from finite entries only falls back to the
    entrywise test.  The sum is ``einsum``'s loop (no BLAS, no warning).
    """
    if x.size >= _SUM_CHECK_MIN and (x.flags.c_contiguous or x.flags.f_contiguous):
        flat = x.ravel(order="K")  # a view of a contiguous array
        if flat.dtype.kind == "c":
            flat = flat.view(f"f{flat.dtype.itemsize // 2}")
        if flat.dtype.kind == "f":
            with np.errstate(over="ignore", invalid="ignore"):
                total = np.einsum("i->", flat)
            if np.isfinite(total):
                return True
    return bool(np.isfinite(x).all())


def is_sparse(x: Any) -> bool:
    """``scipy.sparse.issparse(x)``, answered at once for an ndarray.

    ``issparse`` is an ``isinstance`` check against an abstract base class (about
    a microsecond); the verifiers of a small design ask it dozens of times, mostly
    of dense arrays.
    """
    return type(x) is not np.ndarray and sp.issparse(x)


#: dtype kinds of numpy's numbers and booleans (np.number ∪ np.bool_; "m" is timedelta64)
_NUMERIC_KINDS = frozenset("biufcm")


#: dtypes an ndarray already has when the public functions' parsers would give it back as is
_PARSED_DTYPES = (np.dtype(np.float64), np.dtype(np.complex128))


def _as_array(name: str, value: Any) -> np.ndarray:
    if type(value) is np.ndarray and value.dtype in _PARSED_DTYPES:
        # already float64 or complex128 (what the conversions below give): only the
        # finiteness check is left (the service's arrays and the designer's own come so)
        if value.size and not all_finite(value):
            return _checked_array(name, value)  # names the bad entry
        return value
    return _checked_array(name, value)


def _checked_array(name: str, value: Any) -> np.ndarray:
    if is_sparse(value):
        # np.asarray of a sparse matrix is a 0-d object array; the functions that take
        # array_like work on dense data, so densifying silently could allocate n² memory
        raise InvalidInputError(
            f"{name} is a scipy.sparse matrix, but this function takes a dense array; "
            f"pass {name}.toarray() (the dense designs are O(n²) memory anyway)."
        )
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as err:  # ragged lists and the like
        raise InvalidInputError(f"{name} is not a numeric array: {err}") from err
    if arr.dtype.kind not in _NUMERIC_KINDS:
        raise InvalidInputError(
            f"{name} must be a numeric array (real or complex), got dtype {arr.dtype}; "
            "check for ragged rows or strings."
        )
    if arr.dtype.kind == "c":
        arr = arr.astype(np.complex128, copy=False)
    else:
        arr = arr.astype(np.float64, copy=False)
    if arr.size and not all_finite(arr):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise InvalidInputError(
            f"{name} contains a non-finite value (NaN or inf) at index "
            f"{tuple(int(i) for i in bad)}; "
            "every entry must be a finite number."
        )
    return arr


def as_matrix(
    name: str, value: Any, *, rows: int | None = None, cols: int | None = None
) -> np.ndarray:
    """Return ``value`` as a finite 2-D float64/complex128 array with the given shape."""
    arr = _as_array(name, value)
    if arr.ndim != 2:
        raise InvalidInputError(
            f"{name} must be a 2-D matrix, got an array with {arr.ndim} dimension(s)."
        )
    if arr.shape[0] == 0 or arr.shape[1] == 0:
        raise InvalidInputError(f"{name} is empty (shape {arr.shape}); give at least one agent.")
    if rows is not None and arr.shape[0] != rows:
        raise InvalidInputError(f"{name} must have {rows} rows, got shape {arr.shape}.")
    if cols is not None and arr.shape[1] != cols:
        raise InvalidInputError(f"{name} must have {cols} columns, got shape {arr.shape}.")
    return arr


def as_vector(name: str, value: Any, *, length: int | None = None) -> np.ndarray:
    """Return ``value`` as a finite 1-D float64/complex128 array of the given length."""
    arr = _as_array(name, value)
    if arr.ndim != 1:
        raise InvalidInputError(f"{name} must be a 1-D vector, got an array of shape {arr.shape}.")
    if arr.size == 0:
        raise InvalidInputError(f"{name} is empty; give one entry per agent.")
    if length is not None and arr.size != length:
        raise InvalidInputError(f"{name} must have {length} entries, got {arr.size}.")
    return arr


def as_block_sizes(block_sizes: Sequence[int] | None, n: int) -> np.ndarray:
    """Jordan block sizes as an int array summing to ``n`` (default: ``n`` ones)."""
    if block_sizes is None:
        return np.ones(n, dtype=np.int64)
    try:
        sizes = np.asarray(block_sizes)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"block_sizes must be a list of positive integers: {err}") from err
    if sizes.ndim != 1 or sizes.size == 0 or not np.issubdtype(sizes.dtype, np.integer):
        raise InvalidInputError(
            f"block_sizes must be a non-empty list of positive integers, got {block_sizes!r}."
        )
    if np.any(sizes < 1):
        raise InvalidInputError(f"block_sizes must all be at least 1, got {sizes.tolist()}.")
    if int(sizes.sum()) != n:
        raise InvalidInputError(
            f"block_sizes sum to {int(sizes.sum())} but there are {n} eigenvalues; "
            "they must add up to n."
        )
    return sizes.astype(np.int64)


def is_diagonal(matrix: np.ndarray) -> bool:
    """True when a square matrix has no nonzero entry off its diagonal (exact test)."""
    if matrix.shape[0] != matrix.shape[1]:
        return False
    # every nonzero entry is on the diagonal (no copy of the matrix)
    return int(np.count_nonzero(matrix)) == int(np.count_nonzero(np.diagonal(matrix)))


def _as_float(name: str, value: Any, requirement: str, hint: str = "") -> float:
    """``float(value)`` for a real number (Python or numpy; booleans and strings refused)."""
    if type(value) is float:  # a plain Python float: nothing to check or convert
        return value
    message = f"{name} must be {requirement}, got {value!r}{hint}."
    if isinstance(value, bool | np.bool_ | str | bytes) or np.ndim(value) != 0:
        raise InvalidInputError(message)
    try:
        out = float(value)
    except (TypeError, ValueError) as err:  # None, complex, arrays of several entries
        raise InvalidInputError(message) from err
    return out


def as_tolerance(tol: Any, name: str = "tol") -> float:
    """A relative tolerance: a finite real number in ``(0, 1)`` (np.float32 etc. accepted).

    The one parser of ``tol=`` for the designer's public functions (docs/theory.md §1:
    the zero rule and residual tests are relative to it).  O(1).
    """
    value = _as_float(name, tol, "a number in (0, 1)", "; e.g. 1e-9")
    if not (math.isfinite(value) and 0 < value < 1):
        raise InvalidInputError(f"{name} must be a number in (0, 1), got {tol!r}; e.g. 1e-9.")
    return value


def as_positive(name: str, value: Any, *, allow_none: bool = False) -> float | None:
    """A positive finite real number (None passes through when ``allow_none``).  O(1)."""
    if value is None and allow_none:
        return None
    out = _as_float(name, value, "a positive number")
    if not (math.isfinite(out) and out > 0):
        raise InvalidInputError(f"{name} must be a positive finite number, got {value!r}.")
    return out


def as_eigenvalue(name: str, value: Any) -> complex:
    """A finite complex scalar (real or complex Python/numpy number).  O(1)."""
    if isinstance(value, bool | np.bool_ | str | bytes) or np.ndim(value) != 0:
        raise InvalidInputError(f"{name} must be a finite (complex) number, got {value!r}.")
    try:
        out = complex(value)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(
            f"{name} must be a finite (complex) number, got {value!r}."
        ) from err
    if not (np.isfinite(out.real) and np.isfinite(out.imag)):
        raise InvalidInputError(f"{name} must be a finite (complex) number, got {value!r}.")
    return out


def is_integer(value: Any) -> bool:
    """A Python or numpy integer, and not a boolean (``True`` is an ``int`` in Python).  O(1)."""
    return not isinstance(value, bool | np.bool_) and isinstance(value, int | np.integer)


def as_count(name: str, value: Any, *, minimum: int = 1) -> int:
    """An integer ``≥ minimum`` (booleans refused): sizes, counts, limits.  O(1)."""
    what = "a positive integer" if minimum == 1 else f"an integer ≥ {minimum}"
    if not is_integer(value) or value < minimum:
        raise InvalidInputError(f"{name} must be {what}, got {value!r}.")
    return int(value)


def dense(matrix: Any) -> np.ndarray:
    """A dense ndarray of a dense or ``scipy.sparse`` matrix (sparse ones densified).  O(n²)."""
    return matrix.toarray() if is_sparse(matrix) else np.asarray(matrix)  # type: ignore[no-any-return]
