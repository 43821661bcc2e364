"""Request bodies read raw, parsed off the event loop when large, validated in the worker.

FastAPI parses JSON bodies inside the event loop; for a large body that
blocks every other request.  Routes here take their body through
:func:`json_body` instead: the raw bytes are read with a size limit (413
before anything is parsed) and parsed by :class:`BodyDecoder` — on the loop
when small (orjson needs microseconds), in a worker thread or, for large
bodies, a decoder process (see :mod:`service.decoding`).  The route gets a
:class:`ParsedBody`; the pydantic request model is validated by
:meth:`ParsedBody.validate` in the same worker thread as the designer call
(:func:`service.responses.json_response`), so that a small request crosses
to a thread once, and validators that build arrays never run on the loop.
Errors come back exactly as FastAPI's own: 422 with ``{"detail": [...]}``.

The request model is still documented: :func:`request_body_doc` gives the
``openapi_extra`` that points the operation at the model's schema, and
:mod:`service.openapi` adds those schemas to the document.
"""

from __future__ import annotations

import logging
import os
import pickle
import subprocess
import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Generic, TypeVar

import anyio.to_thread
from fastapi import Depends, Request
from fastapi.exceptions import RequestValidationError
from pydantic import BaseModel, ValidationError

from .decoding import HEADER, JsonBodyError, parse
from .errors import ServiceError
from .settings import Settings, SettingsDep
from .wire import wire_loc

__all__ = [
    "BodyDecoder",
    "ParsedBody",
    "json_body",
    "read_json_body",
    "request_body_doc",
    "REQUEST_MODELS",
    "read_body",
    "LOOP_PARSE_BYTES",
]

ModelT = TypeVar("ModelT", bound=BaseModel)

#: every request model used through json_body, for the OpenAPI document
REQUEST_MODELS: dict[str, type[BaseModel]] = {}

#: bodies up to this size are parsed on the event loop: orjson takes well under
#: 0.1 ms for them, less than the hand-over to a worker thread
LOOP_PARSE_BYTES = 64 * 1024
#: a request waiting for a busy decoder re-checks this often (it is woken when one is free)
_WAIT_RECHECK_SECONDS = 1.0

logger = logging.getLogger("service.requests")


class _DecoderProcess:
    """One decoder process (``python -m service.decoding``) fed through its stdin.

    A plain subprocess rather than ``multiprocessing``: it never re-imports
    the caller's main module, and it exits at end of input, so it cannot
    outlive the service.
    """

    def __init__(self) -> None:
        package_root = str(Path(__file__).resolve().parents[1])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(
            p for p in (package_root, env.get("PYTHONPATH", "")) if p
        )
        self._process = subprocess.Popen(
            [sys.executable, "-m", "service.decoding"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=env,
        )

    def call(self, chunks: list[bytes]) -> tuple[str, Any]:
        stdin, stdout = self._process.stdin, self._process.stdout
        assert stdin is not None and stdout is not None
        stdin.write(HEADER.pack(sum(len(c) for c in chunks)))
        for chunk in chunks:  # the body as it was received: no pickling, no joined copy
            stdin.write(chunk)
        stdin.flush()
        header = stdout.read(HEADER.size)
        if len(header) < HEADER.size:
            raise EOFError("the decoder process stopped")
        (size,) = HEADER.unpack(header)
        reply = stdout.read(size)
        if len(reply) < size:
            raise EOFError("the decoder process stopped")
        return pickle.loads(reply)  # type: ignore[no-any-return]

    def close(self) -> None:
        try:
            if self._process.stdin is not None:
                self._process.stdin.close()  # end of input: the decoder returns
            self._process.wait(timeout=5)
        except (OSError, subprocess.TimeoutExpired):
            self._process.kill()
            self._process.wait()
        finally:
            if self._process.stdout is not None:
                self._process.stdout.close()

    def is_alive(self) -> bool:
        return self._process.poll() is None


class BodyDecoder:
    """Parses JSON bodies: small ones in a thread, large ones in decoder processes.

    Decoder processes are started on the first large body and reused; at
    most ``Settings.decode_workers`` exist, and a request that finds them all
    busy waits for one in its worker thread.  A decoder that stops (or whose
    pipe breaks) is discarded and that body is parsed in a thread instead; so
    is a body the decoder answers ``failed`` on (it stays in use).  Waiting
    requests are woken whenever a decoder is returned, discarded or the
    decoder is closed; after :meth:`close` no decoder is handed out or
    started, and bodies are parsed in threads.
    """

    def __init__(self, settings: Settings) -> None:
        self._threshold = settings.process_decode_bytes
        self._workers = settings.decode_workers
        self._idle: list[_DecoderProcess] = []
        self._all: set[_DecoderProcess] = set()
        self._changed = threading.Condition()
        self._closed = False

    def _acquire(self) -> _DecoderProcess | None:
        """An idle or new decoder, waiting while all are busy; ``None`` once closed."""
        with self._changed:
            while not self._closed:
                if self._idle:
                    return self._idle.pop()
                if len(self._all) < self._workers:
                    try:
                        worker = _DecoderProcess()
                    except OSError as err:  # e.g. no process can be started: parse in a thread
                        logger.warning("decoder process not started (%s)", type(err).__name__)
                        return None
                    self._all.add(worker)
                    return worker
                # notified by _release, _discard and close; the timeout only re-checks
                self._changed.wait(timeout=_WAIT_RECHECK_SECONDS)
            return None

    def _release(self, worker: _DecoderProcess) -> None:
        """Give ``worker`` back after a body (stopped instead when closed meanwhile)."""
        with self._changed:
            keep = not self._closed and worker in self._all
            if keep:
                self._idle.append(worker)
            else:
                self._all.discard(worker)
            self._changed.notify()
        if not keep:
            worker.close()

    def _discard(self, worker: _DecoderProcess) -> None:
        with self._changed:
            self._all.discard(worker)
            self._changed.notify()  # a waiting request may start a new decoder now
        worker.close()

    def _in_process(self, chunks: list[bytes]) -> tuple[str, Any] | None:
        """Runs in a worker thread; ``None`` when no decoder process could do it."""
        worker = self._acquire()
        if worker is None:
            return None
        try:
            result = worker.call(chunks)
        except (EOFError, OSError, ValueError, pickle.UnpicklingError) as err:
            # the process stopped, or its pipe was closed under us (ValueError: shutdown)
            self._discard(worker)
            logger.warning(
                "decoder process stopped (%s); the body is parsed in a thread",
                type(err).__name__,
            )
            return None
        self._release(worker)
        if result[0] == "failed":
            logger.warning(
                "decoder process could not parse a body of %d bytes (%s); parsed in a thread",
                sum(len(c) for c in chunks),
                result[1],
            )
            return None
        return result

    def close(self) -> None:
        """Stop the decoder processes (lifespan shutdown); busy ones stop when released."""
        with self._changed:
            self._closed = True
            idle, self._idle = self._idle, []
            self._all.difference_update(idle)
            self._changed.notify_all()
        for worker in idle:
            worker.close()

    async def parse(self, body: bytes | list[bytes]) -> Any:
        """The JSON document of a body given whole or as the chunks it arrived in."""
        chunks = [body] if isinstance(body, bytes) else body
        size = sum(len(c) for c in chunks)
        if self._threshold and size > self._threshold:
            result = await anyio.to_thread.run_sync(self._in_process, chunks)
            if result is not None:
                status, payload = result
                if status == "json_error":
                    message, position = payload
                    raise JsonBodyError(message, position)
                return payload
        if size <= LOOP_PARSE_BYTES:
            return parse(b"".join(chunks))
        return await anyio.to_thread.run_sync(parse, b"".join(chunks))


async def read_body(request: Request, limit: int) -> list[bytes]:
    """The raw body as received (a list of chunks), refused with 413 as soon as it is known
    to exceed ``limit`` bytes."""
    declared = _content_length(request.scope["headers"])
    if declared is not None and declared.isdigit() and int(declared) > limit:
        raise _too_large(int(declared), limit)
    chunks: list[bytes] = []
    total = 0
    async for chunk in request.stream():
        total += len(chunk)
        if total > limit:
            raise _too_large(total, limit)
        if chunk:
            chunks.append(chunk)
    return chunks


def _content_length(raw: list[tuple[bytes, bytes]]) -> str | None:
    """The first ``Content-Length`` of the ASGI headers (``request.headers.get``, without
    building a ``Headers`` object)."""
    for name, value in raw:
        if name == b"content-length":
            return value.decode("latin-1")
    return None


def _too_large(size: int, limit: int) -> ServiceError:
    return ServiceError(
        413,
        "body_too_large",
        f"the request body has at least {size} bytes, more than the limit of {limit} bytes; "
        "send large arrays in the binary form (base64) or raise FORMATION_MAX_BODY_BYTES.",
        size=size,
        limit=limit,
    )


def clean_errors(err: ValidationError, document: Any = None) -> list[dict[str, Any]]:
    """pydantic errors as FastAPI reports them (loc starts with "body"), JSON-safe and short;
    with the ``document``, locations name only what is in the body (:func:`wire.wire_loc`)."""
    cleaned = []
    for item in err.errors(include_url=False, include_input=False):
        loc = (
            item["loc"]
            if document is None
            else wire_loc(document, item["loc"], missing=item["type"] == "missing")
        )
        entry: dict[str, Any] = {
            "type": item["type"],
            "loc": ["body", *loc],
            "msg": item["msg"],
        }
        if "ctx" in item:
            entry["ctx"] = {
                k: v if isinstance(v, int | float | str) else str(v) for k, v in item["ctx"].items()
            }
        cleaned.append(entry)
    return cleaned


@dataclass(frozen=True, slots=True)
class ParsedBody(Generic[ModelT]):
    """A request body parsed as JSON and not yet validated against its ``model``.

    :meth:`validate` runs in the worker thread of the request (see
    :func:`service.responses.json_response`): validation builds numpy arrays
    (a coo matrix densified up to the agent limits), work that does not
    belong on the event loop.
    """

    model: type[ModelT]
    document: Any
    settings: Settings
    #: bytes of the raw body (0 when the document did not come from a request body)
    size: int = 0
    #: the raw body spells no ``shape`` key: neither the word nor a ``\\u`` escape that
    #: could write it (False when not known)
    shapeless: bool = False

    def validate(self) -> ModelT:
        """The request model, or FastAPI's 422 ``{"detail": [...]}`` (loc starts with "body")."""
        try:
            # the settings reach validators that need limits (e.g. densifying a coo matrix)
            return self.model.model_validate(self.document, context={"settings": self.settings})
        except ValidationError as err:
            raise RequestValidationError(clean_errors(err, self.document)) from None


async def read_json_body(
    request: Request, model: type[ModelT], settings: Settings
) -> ParsedBody[ModelT]:
    """The :class:`ParsedBody` of ``request`` for ``model``: read with the body limit (413),
    parsed (422 ``json_invalid``, duplicated keys included; 422 ``missing`` when empty), not
    validated.  The one body reader of the ``POST`` routes: the endpoint table's routes
    (:mod:`service.routing`) call it directly, other routes through :func:`json_body`."""
    raw = await read_body(request, settings.max_body_bytes)
    if not raw:
        raise RequestValidationError(
            [{"type": "missing", "loc": ["body"], "msg": "Field required"}]
        )
    decoder: BodyDecoder = request.app.state.decoder
    try:
        document = await decoder.parse(raw)
    except JsonBodyError as err:
        raise RequestValidationError(
            [
                {
                    "type": "json_invalid",
                    "loc": ["body", err.position],
                    "msg": "JSON decode error",
                    "ctx": {"error": str(err)},
                }
            ]
        ) from None
    shapeless = len(raw) == 1 and b"shape" not in raw[0] and b"\\u" not in raw[0]
    return ParsedBody(model, document, settings, sum(len(c) for c in raw), shapeless)


def json_body(model: type[ModelT]) -> Callable[..., Any]:
    """A dependency giving the :class:`ParsedBody` of the request (:func:`read_json_body`:
    parsed off the loop when large; validated later, in the request's worker thread)."""
    REQUEST_MODELS[model.__name__] = model

    async def dependency(request: Request, settings: SettingsDep) -> ParsedBody[ModelT]:
        return await read_json_body(request, model, settings)

    dependency.__name__ = f"{model.__name__}_body"
    return Depends(dependency)  # type: ignore[no-any-return]


def request_body_doc(model: type[BaseModel], examples: dict[str, Any] | None = None) -> dict:
    """``openapi_extra`` documenting ``model`` as the JSON request body."""
    REQUEST_MODELS[model.__name__] = model
    media: dict[str, Any] = {"schema": {"$ref": f"#/components/schemas/{model.__name__}"}}
    if examples:
        media["examples"] = examples
    return {"requestBody": {"required": True, "content": {"application/json": media}}}
