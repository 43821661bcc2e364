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
import json
import math
import pickle
import re
import struct
import sys
from collections.abc import Iterable
from itertools import chain
from typing import Any, BinaryIO

import numpy as np
import orjson

__all__ = ["parse", "parse_and_pack", "unparse", "serve", "main", "JsonBodyError", "HEADER"]

#: lists at least this long are tried as one numpy array in the decoder process
_PACK_MIN_LEN = 64
_BINARY = {"float64": "<f8", "complex128": "<c16", "int64": "<i8"}
#: frame header of the decoder pipe: the payload length, little-endian uint64
_HEADER = HEADER = struct.Struct("<Q")
#: orjson's nesting limit: no valid body is deeper
_MAX_DEPTH = 1024


class JsonBodyError(ValueError):
    """The body is not valid JSON; ``position`` is the byte offset of the problem."""

    def __init__(self, message: str, position: int) -> None:
        super().__init__(message)
        self.position = position


#: a JSON string token, and whether a colon follows it (an object key); strings are found
#: left to right, so quotes inside strings never start a token
_STRING = re.compile(rb'"[^"\\]*(?:\\.[^"\\]*)*"(\s*:)?')


def _key_count(text: bytes) -> int:
    """How many object keys the JSON ``text`` spells out (duplicates included)."""
    if b'"' not in text:
        return 0
    colons = _STRING.findall(text)  # one C-level scan: the colon group of every string
    return len(colons) - colons.count(b"")


def _refuse_duplicate_keys(raw: bytes, document: Any) -> None:
    """Raise :class:`JsonBodyError` when an object of ``raw`` repeats a key.

    orjson (like ``json``) keeps the last value of a repeated key without a
    word, so ``{"A": x, "A": y}`` would be designed with ``y``.  The keys the
    text spells out are counted and compared with those of the parsed
    document (counted the same way on its re-serialisation): equal means no
    object repeats a key.  Two scans at C speed; only when they differ is the
    body parsed again (``json`` with ``object_pairs_hook``) to name the key.
    """
    if b'"' not in raw or _key_count(raw) == _document_key_count(document, len(raw)):
        return

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        seen: dict[str, Any] = {}
        for key, value in items:
            if key in seen:
                raise _Duplicate(key)
            seen[key] = value
        return seen

    try:
        json.loads(raw, object_pairs_hook=pairs)
    except _Duplicate as dup:
        token = re.compile(re.escape(json.dumps(dup.key)).encode() + rb"\s*:")
        hits = [m.start() for m in token.finditer(raw)]
        position = hits[1] if len(hits) > 1 else 0
        raise JsonBodyError(
            f"duplicate key {dup.key!r} in an object: each member may appear once "
            "(a repeated key would silently keep only its last value)",
            position,
        ) from None
    except RecursionError:  # too deep for json to name it; the counts differ all the same
        raise JsonBodyError(
            "an object repeats a key: each member may appear once (a repeated key would "
            "silently keep only its last value)",
            0,
        ) from None
    except ValueError:  # json and orjson disagree on this text: keep orjson's reading
        return


#: a document parsed from at most this many bytes has its keys counted by a walk (a few
#: hundred values at most), not by writing it again and scanning the text
_WALK_BYTES = 512


def _document_key_count(document: Any, size: int | None = None) -> int:
    """The number of keys of all objects of a parsed document (``size``: of its text)."""
    if size is not None and size <= _WALK_BYTES:
        return _walk_key_count(document)
    try:
        return _key_count(orjson.dumps(document))
    except orjson.JSONEncodeError:  # deeper than orjson writes (255 levels): walk it
        return _walk_key_count(document)


def _walk_key_count(document: Any) -> int:
    """The keys of a document as orjson parses it (plain ``dict`` and ``list``, no subclass)."""
    count = 0
    stack = [document]
    pop, extend = stack.pop, stack.extend
    while stack:
        item = pop()
        kind = type(item)
        if kind is dict:
            count += len(item)
            extend(item.values())
        elif kind is list:
            extend(item)
    return count


class _Duplicate(Exception):
    def __init__(self, key: str) -> None:
        super().__init__(key)
        self.key = key


def parse(raw: bytes) -> Any:
    """``orjson.loads`` with a picklable error carrying the position; repeated keys refused."""
    try:
        document = orjson.loads(raw)
    except orjson.JSONDecodeError as err:
        raise JsonBodyError(err.msg, int(err.pos)) from None
    _refuse_duplicate_keys(raw, document)
    return document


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


def _packed_list(value: list[Any]) -> Any:
    """One numpy array for a long numeric list (any depth of equal-length lists), else ``None``."""
    if len(value) < _PACK_MIN_LEN or not isinstance(value[0], int | float | list):
        return None
    if isinstance(value[0], bool):
        return None
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError):  # ragged, or deeper than numpy's dimension limit
        return None
    if arr.dtype.kind not in "iuf":
        return None
    # numpy reads true/false as 1/0; the validators refuse them, so such a list stays a list
    flat: Iterable[Any] = value
    for _ in range(arr.ndim - 1):
        flat = chain.from_iterable(flat)
    return None if bool in set(map(type, flat)) else arr


def _pack(value: Any) -> Any:
    """Replace long numeric lists and binary forms by numpy arrays (in place).

    Iterative (an explicit stack of containers), so that the deepest document
    orjson accepts (1024 levels) is packed without recursion; every container
    is visited once.
    """
    if isinstance(value, dict) and "base64" in value and "dtype" in value:
        return _pack_binary(value)
    if isinstance(value, list):
        packed = _packed_list(value)
        if packed is not None:
            return packed
    if not isinstance(value, list | dict):
        return value
    stack: list[list[Any] | dict[str, Any]] = [value]
    while stack:
        container = stack.pop()
        items = container.items() if isinstance(container, dict) else enumerate(container)
        for key, item in items:
            if isinstance(item, dict):
                if "base64" in item and "dtype" in item:
                    container[key] = _pack_binary(item)  # type: ignore[index]
                else:
                    stack.append(item)
            elif isinstance(item, list):
                packed = _packed_list(item)
                if packed is not None:
                    container[key] = packed  # type: ignore[index]
                else:
                    stack.append(item)
    return value


def parse_and_pack(raw: bytes) -> tuple[str, Any]:
    """One body: ``("ok", document)`` or ``("json_error", (msg, pos))``.

    Errors are returned, not raised, so that nothing large (orjson's error
    keeps the whole document) is pickled back.
    """
    try:
        document = orjson.loads(raw)
    except orjson.JSONDecodeError as err:
        return "json_error", (str(err.msg), int(err.pos))
    try:
        _refuse_duplicate_keys(raw, document)
    except JsonBodyError as err:
        return "json_error", (str(err), err.position)
    return "ok", _pack(document)


def _unpack(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "c":  # only a binary form makes a complex array: give it back
            arr = np.ascontiguousarray(value, dtype="<c16")
            return {
                "dtype": "complex128",
                "shape": list(arr.shape),
                "base64": binascii.b2a_base64(arr.tobytes(), newline=False).decode("ascii"),
            }
        return value.tolist()  # real and integer arrays as the numbers they hold
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot serialise {type(value).__name__}")


def unparse(document: Any) -> bytes:
    """JSON text of a parsed (and packed) request document: a body that validates the same.

    The inverse of :func:`parse_and_pack`: numpy arrays go back as the numbers they hold
    (real and integer arrays as JSON numbers, exactly; complex ones in the binary form they
    came in).  Used to keep a request (a job's, or one kept with ``?keep=true``).
    """
    return orjson.dumps(document, default=_unpack, option=orjson.OPT_SERIALIZE_NUMPY)


def _reply(raw: bytes) -> bytes:
    """The pickled answer to one body; any failure is a ``("failed", name)`` answer.

    A failure (say ``MemoryError``) concerns this body only: the process goes
    on, the service parses that body in a thread instead, and the server's
    stderr gets one line naming the exception class — no traceback, no path.
    """
    try:
        return pickle.dumps(parse_and_pack(raw), protocol=5)
    except Exception as err:  # noqa: BLE001 - the process must outlive any one body
        name = type(err).__name__
        print(
            f"formation-designer decoder: a body of {len(raw)} bytes failed ({name}); "
            "the service parses it in a thread",
            file=sys.stderr,
            flush=True,
        )
        return pickle.dumps(("failed", name), protocol=5)


def serve(stdin: BinaryIO, stdout: BinaryIO) -> None:
    """Answer length-prefixed bodies from ``stdin`` on ``stdout`` until end of input."""
    while True:
        header = stdin.read(_HEADER.size)
        if len(header) < _HEADER.size:
            return
        (size,) = _HEADER.unpack(header)
        raw = stdin.read(size)
        if len(raw) < size:
            return
        reply = _reply(raw)
        del raw
        stdout.write(_HEADER.pack(len(reply)))
        stdout.write(reply)
        stdout.flush()


def main() -> None:
    """Decoder-process main loop (``python -m service.decoding``).

    Reads length-prefixed raw bodies from stdin and writes length-prefixed
    pickles of :func:`parse_and_pack` results (or ``("failed", name)``) to
    stdout.  Returns at end of input, so a decoder process never outlives the
    service that feeds it.  The recursion limit is raised above orjson's
    depth limit (1024) so that pickling the deepest valid document succeeds:
    the process answers exactly what a thread parse would.
    """
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 4 * _MAX_DEPTH))
    try:
        serve(sys.stdin.buffer, sys.stdout.buffer)
    except BrokenPipeError:  # the service went away mid-answer
        return


if __name__ == "__main__":
    main()
