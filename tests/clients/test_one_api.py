"""The client's methods and the library's functions name their arguments alike, per endpoint.

For every endpoint of the service's table the client method and the designer
function it serves take the same parameters, in the same order, except the
differences listed in ``RENAMED`` (none: the library takes the wire's names, its
historical call forms are a compatibility path) and the wire-only options (``output``,
``encoding``, ``simulate``, ``render``) and library-only ones (``time_limit`` is the
service's setting, except on the convex endpoints, which take a caller's limit; repair's
``**options`` are the convex ones).
A new difference fails here until it is listed, with its reason.
"""

from __future__ import annotations

import inspect

import pytest

import designer
from formation_client import DesignerClient
from service.endpoints import ENDPOINTS

#: endpoint path → (designer function, client method): the row's ``function`` names both
SERVED = {e.path: (e.function, e.function) for e in ENDPOINTS}
#: library parameters → the client's, where they differ (and why): none.  The library takes
#: the client's and the wire's names (agents, formation, size, gain, t_final and samples,
#: positions, allowed_links); its historical forms (a, b, f, …) are a compatibility path of
#: designer/_compat.py, pinned by tests/designer/test_one_api_forms.py
RENAMED: dict[str, dict[tuple[str, ...], tuple[str, ...]]] = {}
# initial_positions: the start of the trajectory the affine answer carries with simulate
WIRE_ONLY = {"self", "output", "encoding", "simulate", "render", "initial_positions"}
# worst: how many of a study's worst failure sets the answer lists
WIRE_ONLY |= {"worst"}
LIBRARY_ONLY = {"time_limit", "options", "max_samples", "max_work", "rtol", "atol"}
LIBRARY_ONLY |= {"ode_method", "ode_max_evaluations"}
#: the convex endpoints take a caller's time limit (at most the server's)
CALLER_TIME_LIMIT = {"design_topology", "repair"}
#: designs by groups fan out to worker processes or a Dask cluster: a library caller's choice
#: (the service designs one sparse model, up to FORMATION_MAX_SPARSE_CONVEX_AGENTS)
LIBRARY_ONLY_FOR = {"design_topology": {"groups", "group_size", "engine"}}
#: a study's tolerance is the library's default on the wire (the design's own tolerance decides
#: its zeros; a study at another tolerance would judge a different graph than the one answered)
LIBRARY_ONLY_FOR["link_failures"] = {"tol"}
#: repair(**options) passes these to designer.convex_repair (method="convex")
OPTIONS = {"repair": ["certificate", "alpha", "hops", "time_limit"]}
# where a study's tasks run is the service's choice (FORMATION_DASK_ADDRESS, a job's pool)
LIBRARY_ONLY |= {"engine", "workers", "chunk_size", "progress"}


def _client_names(lib: str, names: list[str]) -> list[str]:
    out, i = [], 0
    renamed = RENAMED.get(lib, {})
    while i < len(names):
        for old, new in renamed.items():
            if tuple(names[i : i + len(old)]) == old:
                out.extend(new)
                i += len(old)
                break
        else:
            out.append(names[i])
            i += 1
    return out


def test_every_endpoint_is_served_by_a_library_function_and_a_client_method():
    for lib, method in SERVED.values():
        assert callable(getattr(designer, lib)) and callable(getattr(DesignerClient, method))


@pytest.mark.parametrize("path", sorted(SERVED))
def test_client_signature_follows_the_library(path):
    lib, method = SERVED[path]
    library = list(inspect.signature(getattr(designer, lib)).parameters)
    client = list(inspect.signature(getattr(DesignerClient, method)).parameters)
    keep = {"time_limit"} if lib in CALLER_TIME_LIMIT else set()
    names = _client_names(lib, library) + OPTIONS.get(lib, [])
    only = (LIBRARY_ONLY - keep) | LIBRARY_ONLY_FOR.get(lib, set())
    expected = [p for p in names if p not in only]
    got = [p for p in client if p not in WIRE_ONLY]
    assert sorted(got) == sorted(expected), (path, got, expected)
    # the positional part (the data) comes in the same order
    positional = [
        p.name
        for p in inspect.signature(getattr(DesignerClient, method)).parameters.values()
        if p.kind is p.POSITIONAL_OR_KEYWORD and p.name != "self"
    ]
    assert positional == [p for p in expected if p in positional], (path, positional)
