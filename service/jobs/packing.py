"""Stored JSON with its large arrays in binary: what the job store keeps (docs/jobs.md).

A request or an answer is JSON text; its long numeric lists (and the base64 text of binary
arrays) are most of it.  :func:`pack` takes them out as raw little-endian arrays — 8 bytes
a number instead of 18 to 25 characters, base64 text as the bytes it spells — and keeps the
rest as a JSON skeleton; :func:`unpack` puts the same text back together.  Exactness is
checked when packing: a document that would not come back byte for byte is kept as its
text.  The store compresses either form (zlib).

Layout: ``b"FDP1"``, the skeleton's length (uint64 LE), the skeleton (JSON, each array
replaced by ``{"\\u0000": i}``), then per array a kind byte (``f`` float64; ``1``, ``2``,
``4``, ``8``: integers of that many bytes; ``b`` bytes), its number of dimensions, each
dimension (uint64 LE) and its data, byte-shuffled (every number's first byte, then every
second byte, …: the exponents and high bytes repeat, which zlib then finds).
"""

from __future__ import annotations

import binascii
import re
import struct
from typing import Any

import numpy as np
import orjson

__all__ = ["pack", "unpack", "MAGIC", "MIN_NUMBERS"]

MAGIC = b"FDP1"
#: lists shorter than this stay in the skeleton (not worth a header)
MIN_NUMBERS = 64
_U64 = struct.Struct("<Q")
_KEY = "\u0000"


def _numeric(value: list[Any]) -> np.ndarray | None:
    """A 1-D or 2-D list of only floats, or of only ints, as an array (else None)."""
    if len(value) < MIN_NUMBERS and not (value and isinstance(value[0], list)):
        return None
    rows = value if value and isinstance(value[0], list) else [value]
    width = len(rows[0])
    kinds = set()
    for row in rows:
        if not isinstance(row, list) or len(row) != width:
            return None
        kinds.update(map(type, row))
        if len(kinds) > 1:
            return None
    if len(rows) * width < MIN_NUMBERS or kinds not in ({float}, {int}):
        return None
    try:
        arr = np.array(value, dtype=np.float64 if kinds == {float} else np.int64)
    except OverflowError:  # an integer beyond int64
        return None
    return arr


def _binary_bytes(value: dict[str, Any]) -> bytes | None:
    if set(value) != {"dtype", "shape", "base64"} or not isinstance(value["base64"], str):
        return None
    try:
        return binascii.a2b_base64(value["base64"], strict_mode=True)
    except (binascii.Error, ValueError):
        return None


def _take(document: Any, arrays: list[Any]) -> Any:
    """Replace (in place) long numeric lists and base64 texts by placeholders."""
    if not isinstance(document, dict | list):
        return document
    stack: list[Any] = [document]
    while stack:
        container = stack.pop()
        items = container.items() if isinstance(container, dict) else enumerate(container)
        for key, item in items:
            if isinstance(item, dict):
                raw = _binary_bytes(item)
                if raw is not None:
                    arrays.append(raw)
                    item["base64"] = {_KEY: len(arrays) - 1}
                else:
                    stack.append(item)
            elif isinstance(item, list) and item:
                arr = _numeric(item)
                if arr is not None:
                    arrays.append(arr)
                    container[key] = {_KEY: len(arrays) - 1}
                elif isinstance(item[0], dict | list) or isinstance(item[-1], dict | list):
                    stack.append(item)
    return document


#: a placeholder as it appears in the skeleton's text (a quote inside a JSON string is
#: always escaped, so this text only ever is the placeholder object itself)
_PLACEHOLDER = re.compile(rb'\{"\\u0000":(\d+)\}')


#: kind byte → stored dtype: float64, and integers in the narrowest width that holds them
_DTYPES = {
    b"f": np.dtype("<f8"),
    b"1": np.dtype("<i1"),
    b"2": np.dtype("<i2"),
    b"4": np.dtype("<i4"),
    b"8": np.dtype("<i8"),
}


def _encode(arr: np.ndarray) -> tuple[bytes, bytes]:
    """``(kind, bytes)``: integers narrowed, then the bytes shuffled (all first bytes, all
    second bytes, …), which lets zlib find the repeated exponents and high bytes."""
    kind = b"f"
    if arr.dtype.kind == "i":
        low, high = (int(arr.min()), int(arr.max())) if arr.size else (0, 0)
        for width in (1, 2, 4, 8):
            info = np.iinfo(f"i{width}")
            if info.min <= low and high <= info.max:
                kind = str(width).encode()
                break
    dtype = _DTYPES[kind]
    raw = np.ascontiguousarray(arr, dtype=dtype).view(np.uint8)
    return kind, raw.reshape(-1, dtype.itemsize).T.tobytes()


def _decode(data: bytes, dtype: np.dtype, shape: list[int]) -> np.ndarray:
    shuffled = np.frombuffer(data, dtype=np.uint8).reshape(dtype.itemsize, -1)
    return shuffled.T.copy().view(dtype).reshape(shape)


def pack(text: bytes) -> bytes:
    """``text`` (JSON) with its large arrays in binary; ``text`` itself when it has none
    or would not come back exactly."""
    try:
        document = orjson.loads(text)
    except orjson.JSONDecodeError:
        return text
    arrays: list[Any] = []
    skeleton = orjson.dumps(_take(document, arrays))
    if not arrays:
        return text
    parts = [MAGIC, _U64.pack(len(skeleton)), skeleton]
    for item in arrays:
        if isinstance(item, bytes):
            parts += [b"b\x01", _U64.pack(len(item)), item]
        else:
            kind, data = _encode(item)
            parts += [kind, bytes([item.ndim]), *(_U64.pack(d) for d in item.shape), data]
    packed = b"".join(parts)
    return packed if unpack(packed) == text else text


def unpack(data: bytes) -> bytes:
    """The JSON text :func:`pack` was given (text that was kept as text is returned as is)."""
    if not data.startswith(MAGIC):
        return data
    (size,) = _U64.unpack_from(data, len(MAGIC))
    at = len(MAGIC) + _U64.size
    skeleton = data[at : at + size]
    at += size
    pieces: list[bytes] = []
    while at < len(data):
        kind, ndim = data[at : at + 1], data[at + 1]
        at += 2
        shape = [_U64.unpack_from(data, at + 8 * i)[0] for i in range(ndim)]
        at += 8 * ndim
        if kind == b"b":
            text = binascii.b2a_base64(data[at : at + shape[0]], newline=False)
            pieces.append(b'"' + text + b'"')
            at += shape[0]
            continue
        dtype = _DTYPES[kind]
        count = int(np.prod(shape))
        arr = _decode(data[at : at + count * dtype.itemsize], dtype, shape)
        if kind != b"f":
            arr = arr.astype(np.int64)
        pieces.append(orjson.dumps(arr, option=orjson.OPT_SERIALIZE_NUMPY))
        at += count * dtype.itemsize
    return _PLACEHOLDER.sub(lambda m: pieces[int(m.group(1))], skeleton)
