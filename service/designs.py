"""Designs by id: answers kept in the job store, and requests that refer to them.

Any ``POST`` endpoint of the table keeps its answer with ``?keep=true``: the request and the
answer go into the job store (:meth:`service.jobs.store.JobStore.keep`) and the answer
carries ``Design-Id`` and ``Location: /v1/designs/{id}`` headers.  A job that succeeded is
kept the same way under its job id.  ``/v1/simulate``, ``/v1/repair`` and the studies take
``design_id`` instead of the request that makes the design: the kept request is made again
(designs are pure computations, so it gives the kept design), exactly as if it had been
sent.  Kept answers expire with finished jobs (``FORMATION_JOB_TTL``).
"""

from __future__ import annotations

import threading
from typing import Any

import orjson

from .decoding import unparse
from .errors import ServiceError
from .jobs.store import JobStore, Kept, open_store
from .settings import Settings

__all__ = ["store_for", "keep", "kept", "reference", "DESIGN_ID_PATTERN"]

#: ids are 32 hex digits (job ids and kept answers alike)
DESIGN_ID_PATTERN = "^[0-9a-f]{32}$"

_stores: dict[tuple[str | None, str], JobStore] = {}
_lock = threading.Lock()


def store_for(settings: Settings) -> JobStore:
    """The job store the settings name, opened once per process."""
    key = (settings.database_url, str(settings.data_dir))
    store = _stores.get(key)
    if store is None:
        with _lock:
            store = _stores.get(key)
            if store is None:
                store = _stores[key] = open_store(settings.database_url, settings.data_dir)
    return store


def keep(settings: Settings, endpoint: str, document: Any, answer: bytes) -> str:
    """Keep ``answer`` of ``endpoint`` and its request ``document``; the id to refer to it."""
    return store_for(settings).keep(endpoint, unparse(document), answer)


def kept(settings: Settings, design_id: str) -> Kept:
    """The kept answer ``design_id`` (404 ``not_found`` when there is none)."""
    found = store_for(settings).kept(design_id)
    if found is None:
        raise ServiceError(
            404,
            "not_found",
            f"no kept design {design_id!r}: it may have expired (FORMATION_JOB_TTL), or it was "
            "never kept; keep an answer with ?keep=true or use a succeeded job's id.",
        )
    return found


def reference(settings: Settings, design_id: str, allowed: tuple[str, ...]) -> tuple[str, Any]:
    """``(endpoint, request body)`` of the kept design ``design_id``, made by one of ``allowed``."""
    found = kept(settings, design_id)
    if found.endpoint not in allowed:
        raise ServiceError(
            422,
            "invalid_input",
            f"design_id {design_id!r} is an answer of {found.endpoint}, not a design; give the "
            "id of an answer of " + ", ".join(allowed) + ".",
        )
    return found.endpoint, orjson.loads(found.body)
