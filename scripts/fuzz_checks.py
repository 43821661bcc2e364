"""The project's own schemathesis checks (issue 8, item 1), beside the built-in ones.

Imported by ``tests/service/test_fuzz.py`` and loaded by ``make fuzz``
(``SCHEMATHESIS_HOOKS=scripts.fuzz_checks``); importing registers them with
schemathesis.

* :func:`problem_details` — every 4xx that is not FastAPI's validation body
  (422 ``application/json`` with ``{"detail": [...]}``) is an RFC 9457
  ``application/problem+json`` document with ``type``, ``title``,
  ``status`` (the answer's), ``detail`` and a ``code``.
* :func:`no_internals` — no answer shows a traceback, a source location or a
  path of the machine that serves it.
* :func:`request_id_header` — every answer names its request id.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path
from typing import Any

import schemathesis

__all__ = ["problem_details", "no_internals", "request_id_header", "CHECKS", "BUILTIN_CHECKS"]

ROOT = Path(__file__).resolve().parents[1]
_SOURCE_LOCATION = re.compile(r'File "[^"]*", line \d+')
_MACHINE_PATHS = tuple(sorted({str(ROOT), sys.prefix, sys.base_prefix}))

#: schemathesis' checks that apply (positive_data_acceptance does not: a request that
#: fits the schema may still be one that cannot be designed, a documented 422)
BUILTIN_CHECKS = (
    "not_a_server_error",
    "status_code_conformance",
    "content_type_conformance",
    "response_headers_conformance",
    "response_schema_conformance",
    "negative_data_rejection",
    "missing_required_header",
    "unsupported_method",
)


def _media_type(response: Any) -> str:
    values = response.headers.get("content-type") or [""]
    return str(values[0]).split(";")[0].strip().lower()


def _json(response: Any) -> Any:
    try:
        return json.loads(response.content)
    except ValueError as err:
        raise AssertionError(f"{response.status_code} answer is not JSON: {err}") from None


@schemathesis.check
def problem_details(ctx: Any, response: Any, case: Any) -> bool | None:
    """A 4xx is FastAPI's validation body (422) or an RFC 9457 problem document."""
    status = response.status_code
    if not 400 <= status < 500:
        return None
    media = _media_type(response)
    body = _json(response)
    if status == 422 and media == "application/json":
        detail = body.get("detail") if isinstance(body, dict) else None
        assert isinstance(detail, list) and detail, "a 422 JSON body must be {'detail': [...]}"
        for item in detail:
            assert isinstance(item, dict), f"validation item {item!r} is not an object"
            assert isinstance(item.get("msg"), str) and isinstance(item.get("type"), str)
            assert isinstance(item.get("loc"), list), f"validation item without loc: {item!r}"
        return True
    assert media == "application/problem+json", (
        f"{status} answered as {media or 'no media type'}, not application/problem+json"
    )
    assert isinstance(body, dict), "a problem document must be an object"
    for key, kind in (("type", str), ("title", str), ("detail", str), ("code", str)):
        assert isinstance(body.get(key), kind) and body[key], f"problem document without {key}"
    assert body.get("status") == status, f"problem status {body.get('status')} ≠ {status}"
    assert body["type"] == f"urn:formation-designer:{body['code']}", "type does not name the code"
    return True


@schemathesis.check
def no_internals(ctx: Any, response: Any, case: Any) -> bool | None:
    """No traceback, no source location, no path of this machine in any answer."""
    text = response.content.decode("utf-8", "replace")
    assert "Traceback (most recent call last)" not in text, "a traceback in the answer"
    assert not _SOURCE_LOCATION.search(text), "a source location in the answer"
    for path in _MACHINE_PATHS:
        assert path not in text, "a path of the server's machine in the answer"
    return True


@schemathesis.check
def request_id_header(ctx: Any, response: Any, case: Any) -> bool | None:
    """Every answer carries ``X-Request-ID``."""
    values = response.headers.get("x-request-id") or []
    assert values and values[0], "no X-Request-ID header"
    return True


#: the custom checks, for ``case.call_and_validate(additional_checks=CHECKS)``
CHECKS = (problem_details, no_internals, request_id_header)
