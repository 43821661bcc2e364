"""Parsing request bodies without holding up the event loop.

``orjson.loads`` holds the interpreter lock for the whole document: about
1.6 s for the 100 MB of JSON text of a dense n = 1500 request.  Run in a
worker *thread* that would still stall every other request (``/health``
included) for that long, so bodies above ``Settings.process_decode_bytes``
are parsed in a separate decoder *process*, which also turns every long
numeric list and every binary array into a numpy array there; only compact
arrays travel back (pickled buffers).  Small bodies are parsed in a worker
thread.

This module is imported by the decoder process: it must stay light (numpy
and orjson only, no web framework).
"""

from __future__ import annotations

import binascii
import math
import pickle
import struct
import sys
from typing import Any

import numpy as np
import orjson

__all__ = ["parse", "parse_and_pack", "main", "JsonBodyError", "HEADER"]

#: lists at least this long are tried as one numpy array in the decoder process
_PACK_MIN_LEN = 64
_BINARY = {"float64": "<f8", "complex128": "<c16", "int64": "<i8"}
#: frame header of the decoder pipe: the payload length, little-endian uint64
_HEADER = HEADER = struct.Struct("<Q")


class JsonBodyError(ValueError):
    """The body is not valid JSON; ``position`` is the byte offset of the problem."""

    def __init__(self, message: str, position: int) -> None:
        super().__init__(message)
        self.position = position


def parse(raw: bytes) -> Any:
    """``orjson.loads`` with a picklable error carrying the position."""
    try:
        return orjson.loads(raw)
    except orjson.JSONDecodeError as err:
        raise JsonBodyError(err.msg, int(err.pos)) from None


def _pack_binary(value: dict[str, Any]) -> Any:
    """Decode a well-formed binary form here; leave anything doubtful to the validators."""
    name = value.get("dtype")
    dtype = _BINARY.get(name) if isinstance(name, str) else None
    shape = value.get("shape")
    text = value.get("base64")
    if (
        dtype is None
        or not isinstance(text, str)
        or not isinstance(shape, list)
        or len(shape) > 2
        or not all(type(s) is int and s >= 0 for s in shape)
    ):
        return value
    expected = math.prod(shape) * np.dtype(dtype).itemsize
    try:
        buf = binascii.a2b_base64(text, strict_mode=True)
    except (binascii.Error, ValueError):
        return value
    if len(buf) != expected:
        return value
    return np.frombuffer(buf, dtype=dtype).reshape(shape).copy()


def _pack(value: Any) -> Any:
    """Replace long numeric lists and binary forms by numpy arrays (in place, recursively)."""
    if isinstance(value, dict):
        if "base64" in value and "dtype" in value:
            return _pack_binary(value)
        for key, item in value.items():
            if isinstance(item, list | dict):
                value[key] = _pack(item)
        return value
    if isinstance(value, list):
        if len(value) >= _PACK_MIN_LEN and isinstance(value[0], int | float | list):
            first = value[0]
            if not isinstance(first, bool):
                try:
                    arr = np.asarray(value)
                except (ValueError, TypeError):
                    arr = None
                if arr is not None and arr.dtype.kind in "iuf":
                    return arr
        for i, item in enumerate(value):
            if isinstance(item, list | dict):
                value[i] = _pack(item)
        return value
    return value


def parse_and_pack(raw: bytes) -> tuple[str, Any]:
    """Decoder-process entry point: ``("ok", document)`` or ``("json_error", (msg, pos))``.

    Errors are returned, not raised, so that nothing large (orjson's error
    keeps the whole document) is pickled back.
    """
    try:
        document = orjson.loads(raw)
    except orjson.JSONDecodeError as err:
        return "json_error", (str(err.msg), int(err.pos))
    return "ok", _pack(document)


def main() -> None:
    """Decoder-process main loop (``python -m service.decoding``).

    Reads length-prefixed raw bodies from stdin and writes length-prefixed
    pickles of :func:`parse_and_pack` results to stdout.  Returns at end of
    input, so a decoder process never outlives the service that feeds it.
    """
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    while True:
        header = stdin.read(_HEADER.size)
        if len(header) < _HEADER.size:
            return
        (size,) = _HEADER.unpack(header)
        raw = stdin.read(size)
        if len(raw) < size:
            return
        reply = pickle.dumps(parse_and_pack(raw), protocol=5)
        stdout.write(_HEADER.pack(len(reply)))
        stdout.write(reply)
        stdout.flush()


if __name__ == "__main__":
    main()
