"""Answers as JSON bytes: pre-serialised pieces, one ``orjson`` call for a small answer.

The encoders of :mod:`service.wire` build plain dicts whose large arrays are
pre-serialised :class:`Raw` / :class:`RawParts` pieces (:func:`json_numbers`
writes them a block of rows at a time), and :func:`to_chunks` turns a body into
a list of byte pieces: no single call holds the interpreter lock for long, and
no answer is copied whole.  Small arrays (at most :data:`SMALL_ARRAY` numbers)
stay Python lists, written by orjson in the answer's one call with the same text:
pre-serialising each cost more than a five-agent design's numbers.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import orjson

__all__ = ["Raw", "RawParts", "to_chunks", "dumps", "json_numbers", "SMALL_ARRAY", "NUMPY_OPTS"]

_JSON_BLOCK = 1 << 16  # numbers per orjson call when writing large arrays
NUMPY_OPTS = _NUMPY_OPTS = orjson.OPT_SERIALIZE_NUMPY


class Raw(bytes):
    """Pre-serialised JSON text, written into a response as it is."""


class RawParts(list[bytes]):
    """Pre-serialised JSON text in several pieces (never joined into one large copy)."""


#: an answer whose pre-serialised pieces total at most this many bytes is written by one
#: ``orjson.dumps`` (the pieces as :class:`orjson.Fragment`), not piece by piece
_ONE_CALL_BYTES = 256 * 1024


class _TooLarge(Exception):
    """Raised inside ``orjson.dumps`` when the pieces exceed ``_ONE_CALL_BYTES``."""


def _one_call(obj: Any) -> bytes | None:
    """``obj`` as JSON in one ``orjson.dumps`` call, or None when its pieces are large.

    ``orjson`` hands :class:`Raw` and :class:`RawParts` (and subclasses of
    ``str``/``int``/``dict``/``list``, with ``OPT_PASSTHROUGH_SUBCLASS``) to
    ``default``, which returns the pre-serialised text as a fragment: the same
    bytes as :func:`to_chunks`'s walk, without a Python call per key.
    """
    budget = [_ONE_CALL_BYTES]

    def default(value: Any) -> Any:
        if isinstance(value, Raw | RawParts):
            text = bytes(value) if isinstance(value, Raw) else b"".join(value)
            budget[0] -= len(text)
            if budget[0] < 0:
                raise _TooLarge
            return orjson.Fragment(text)
        if isinstance(value, str):
            return str(value)
        if isinstance(value, bool | int):
            return int(value)
        if isinstance(value, dict):
            return {str(k): v for k, v in value.items()}
        if isinstance(value, list):
            return list(value)
        return _default(value)

    try:
        return orjson.dumps(obj, default=default, option=_ONE_CALL_OPTS)
    except orjson.JSONEncodeError as err:
        if isinstance(err.__cause__, _TooLarge):
            return None
        raise


_ONE_CALL_OPTS = _NUMPY_OPTS | orjson.OPT_PASSTHROUGH_SUBCLASS | orjson.OPT_NON_STR_KEYS


def to_chunks(obj: Any) -> list[bytes]:
    """Serialise a response body into a list of byte pieces (no giant single copy).

    :class:`Raw` leaves (large arrays, edge lists, base64 strings) are passed
    through; everything else is small and goes through ``orjson``.  An answer
    whose pieces are small (the common case) is written by one ``orjson`` call.
    """
    whole = _one_call(obj)
    if whole is not None:
        return [whole]
    out: list[bytes] = []

    def walk(value: Any) -> None:
        if isinstance(value, Raw):
            out.append(value)
        elif isinstance(value, RawParts):
            out.extend(value)
        elif isinstance(value, dict):
            out.append(b"{")
            for i, (key, item) in enumerate(value.items()):
                out.append((b"," if i else b"") + orjson.dumps(str(key)) + b":")
                walk(item)
            out.append(b"}")
        elif isinstance(value, list | tuple):
            out.append(b"[")
            for i, item in enumerate(value):
                if i:
                    out.append(b",")
                walk(item)
            out.append(b"]")
        else:
            out.append(orjson.dumps(value, option=_NUMPY_OPTS, default=_default))

    walk(obj)
    return out


def dumps(obj: Any) -> bytes:
    """Serialise a response body (numpy scalars, arrays and :class:`Raw` pieces allowed)."""
    return b"".join(to_chunks(obj))


def _default(obj: Any) -> Any:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, set | frozenset):
        return sorted(obj)
    raise TypeError(f"cannot serialise {type(obj).__name__}")


#: arrays of at most this many numbers are left as Python lists: orjson writes them in the
#: one call of :func:`to_chunks`, with the same text as a pre-serialised piece (one
#: ``orjson.dumps`` and a :class:`Raw` each cost more than the numbers of a small design)
SMALL_ARRAY = 256


def json_numbers(arr: np.ndarray) -> Raw | RawParts | list[Any]:
    """A 1-D or 2-D real/int array as JSON text, a block at a time (a small one as a list)."""
    if arr.ndim and arr.size <= SMALL_ARRAY:
        return arr.tolist()  # Python floats and ints: orjson writes them as it writes numpy's
    arr = np.ascontiguousarray(arr)
    if arr.dtype.kind == "f":
        arr = arr.astype(np.float64, copy=False)
    if arr.size <= _JSON_BLOCK or arr.ndim == 0:
        return Raw(orjson.dumps(arr, option=_NUMPY_OPTS))
    if arr.ndim == 1:
        step = _JSON_BLOCK
    else:
        step = max(1, _JSON_BLOCK // max(1, arr.shape[1]))
    parts = RawParts([b"["])
    for start in range(0, arr.shape[0], step):
        if start:
            parts.append(b",")
        parts.append(orjson.dumps(arr[start : start + step], option=_NUMPY_OPTS)[1:-1])
    parts.append(b"]")
    return parts
