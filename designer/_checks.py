"""Input checks shared by the designer's public functions (private)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import InvalidInputError

__all__ = ["as_matrix", "as_vector", "as_block_sizes", "is_diagonal"]

#: dtype kinds of numpy's numbers and booleans (np.number ∪ np.bool_; "m" is timedelta64)
_NUMERIC_KINDS = frozenset("biufcm")


def _as_array(name: str, value: Any) -> np.ndarray:
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as err:  # ragged lists and the like
        raise InvalidInputError(f"{name} is not a numeric array: {err}") from err
    if arr.dtype.kind not in _NUMERIC_KINDS:
        raise InvalidInputError(
            f"{name} must be a numeric array (real or complex), got dtype {arr.dtype}; "
            "check for ragged rows or strings."
        )
    if np.iscomplexobj(arr):
        arr = arr.astype(np.complex128, copy=False)
    else:
        arr = arr.astype(np.float64, copy=False)
    if arr.size and not np.isfinite(arr).all():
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
