"""``post``: any request body to any ``POST`` path, its answer parsed by the path's result type.

The builder of ``DesignerClient.post`` (an example's body, a body written by hand); the
parser is the table's (:func:`formation_client._table.parse_for`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ._endpoints import Call, Options, value_body
from ._table import parse_for

__all__ = ["post"]


def post(opts: Options, endpoint: str, body: Mapping[str, Any]) -> Call[Any]:
    """Send any request ``body`` to the ``POST`` ``endpoint`` (e.g. an example's).

    numpy arrays inside ``body`` are encoded; the answer is parsed into the
    endpoint's result type (a decoded dict for endpoints the client does not
    know).
    """
    if not endpoint.startswith("/"):
        raise ValueError(f"endpoint must be a path such as /v1/assign, got {endpoint!r}.")
    encoded = value_body(dict(body), "body", opts)
    return Call("POST", endpoint, encoded, parse_for(endpoint))
