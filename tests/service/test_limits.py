"""Limits are checked from the request, before any work (review findings S1-2, S1-3, S1-4, S2-4).

Each refusal is a 422 ``limit_exceeded`` (or FastAPI's validation body for
a coo shape) that names the limit.  "Before any work" is checked on real
properties: the designer call is replaced by one that fails the test, or the
memory allocated while answering is traced; every request runs under
``anyio.fail_after``, so a regression that starts the work shows up as a
timeout instead of hanging the suite.
"""

from __future__ import annotations

import copy
import tracemalloc
from typing import Any

import anyio
import httpx
import numpy as np
import pytest

from designer.groups import balanced_group_sizes, balanced_groups
from service import calls
from service.examples import EXAMPLES
from service.main import create_app
from service.settings import Settings

SQUARE = next(e for e in EXAMPLES if e.name == "square").body
PENTAGON = next(e for e in EXAMPLES if e.name == "pentagon_formation").body
CHOICE = next(e for e in EXAMPLES if e.endpoint == "/v1/topology/eigenvalues").body

#: seconds a refused request may take in these tests (a client-side bound, not an assertion)
BOUND = 20


def post(path: str, body: Any, **overrides: Any) -> httpx.Response:
    """POST to an in-process app with ``overrides`` as settings, under ``anyio.fail_after``."""

    async def run() -> httpx.Response:
        app = create_app(Settings(**overrides))
        transport = httpx.ASGITransport(app=app)
        with anyio.fail_after(BOUND):
            async with httpx.AsyncClient(transport=transport, base_url="http://test") as c:
                return await c.post(path, json=body)

    return anyio.run(run)


def problem(r: httpx.Response, code: str = "limit_exceeded") -> dict[str, Any]:
    assert r.status_code == 422, r.text
    assert r.headers["content-type"] == "application/problem+json", r.text
    data = r.json()
    assert data["code"] == code, data
    return data


def schema_message(r: httpx.Response) -> str:
    assert r.status_code == 422, r.text
    assert r.headers["content-type"] == "application/json", r.text
    return " ".join(d["msg"] for d in r.json()["detail"])


@pytest.fixture
def no_design(monkeypatch):
    """Every designer entry point the service calls fails the test if it is reached."""

    def forbid(name: str):
        def called(*args: Any, **kwargs: Any) -> Any:
            raise AssertionError(f"designer.{name} ran although a limit refuses the request")

        return called

    for name in (
        "assign",
        "formation",
        "rigid_formation",
        "circular_motion",
        "hierarchical",
        "choose_eigenvalues",
        "design_topology",
        "simulate",
    ):
        monkeypatch.setattr(calls.designer, name, forbid(name))


# --------------------------------------------------------------------------- S1-2 coo shapes


@pytest.mark.parametrize(
    "shape", [[10**8, 4], [10**12, 4], [2**63, 4], [4, 2**40]], ids=["1e8", "1e12", "2^63", "cols"]
)
def test_a_huge_coo_shape_is_refused_before_anything_is_allocated(shape):
    body = copy.deepcopy(SQUARE)
    body["A"] = {"format": "coo", "shape": shape, "row": [], "col": [], "re": []}
    tracemalloc.start()
    try:
        r = post("/v1/assign", body)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    message = schema_message(r)
    assert message.startswith("Value error, A:") and "exceeds the dense limit of 2000" in message
    # CSR's index array alone would be 8 bytes per row: 800 MB for 10⁸ rows
    assert peak < 64 * 2**20, f"{peak / 2**20:.0f} MiB traced while refusing an 81-byte matrix"


def test_a_coo_shape_is_checked_against_the_configured_dense_limit():
    body = copy.deepcopy(SQUARE)
    body["B"] = {"format": "coo", "shape": [4, 4], "row": [0], "col": [0], "re": [1.0]}
    message = schema_message(post("/v1/assign", body, max_dense_agents=3))
    assert "B: coo shape [4, 4] exceeds the dense limit of 3 agents" in message


def test_more_coo_entries_than_cells_are_refused():
    body = copy.deepcopy(SQUARE)
    body["B"] = {"format": "coo", "shape": [2, 2], "row": [0] * 5, "col": [0] * 5, "re": [1] * 5}
    message = schema_message(post("/v1/assign", body))
    assert "5 coo entries for a 2×2 matrix of 4 cells" in message


# --------------------------------------------------------------------------- S1-3 eigenvalues


def _choice_body(n: int, **changes: Any) -> dict[str, Any]:
    rng = np.random.default_rng(5)
    V = np.eye(n) + 0.1 * rng.standard_normal((n, n))
    V[:, 0] = 1
    return {
        "agents": {"a": [0.0] * n, "b": [1.0] * n},
        "eigenvectors": V.tolist(),
        "objective": "gain",
        "margin": 1.0,
        **changes,
    }


@pytest.mark.parametrize(
    "changes",
    [{"objective": "sparsity", "rounds": 1}, {"gain_norm": "max"}],
    ids=["sparsity", "max-norm"],
)
def test_eigenvalue_choice_with_dense_maps_is_limited_like_the_convex_models(changes, no_design):
    n = 9
    data = problem(
        post("/v1/topology/eigenvalues", _choice_body(n, **changes), max_convex_agents=8)
    )
    assert data["agents"] == n and data["limit"] == 8
    assert "FORMATION_MAX_CONVEX_AGENTS" in data["detail"]
    assert "gain_norm 'fro'" in data["detail"]  # says what goes further


def test_eigenvalue_choice_lp_has_its_own_limit(no_design):
    n = 9
    data = problem(post("/v1/topology/eigenvalues", _choice_body(n), max_eigenvalue_agents=8))
    assert data["agents"] == n and data["limit"] == 8
    assert "FORMATION_MAX_EIGENVALUE_AGENTS" in data["detail"]
    assert "/v1/assign" in data["detail"]


def test_eigenvalue_choice_lp_is_not_held_to_the_convex_limit():
    """The Frobenius LP at n = 9 with a convex limit of 8: designed, and the zeros hold."""
    body = _choice_body(9, zero_edges=[{"source": 3, "target": 1}])
    r = post("/v1/topology/eigenvalues", body, max_convex_agents=8)
    assert r.status_code == 200, r.text
    out = r.json()
    M = np.asarray(out["closed_loop"]["re"]) + 1j * np.asarray(out["closed_loop"]["im"])
    assert abs(M[1, 3]) <= 1e-9 * max(1.0, np.abs(M).max())


def test_the_paper_example_is_inside_both_eigenvalue_limits():
    r = post("/v1/topology/eigenvalues", CHOICE)
    assert r.status_code == 200, r.text


# --------------------------------------------------------------------------- S1-4 hierarchical


def _hier_body(n: int, **changes: Any) -> dict[str, Any]:
    th = 2 * np.pi * np.arange(n) / n
    return {
        "agents": {"a": [0.0] * n, "b": [1.0] * n},
        "formation": {"re": np.cos(th).tolist(), "im": np.sin(th).tolist()},
        **changes,
    }


@pytest.mark.parametrize(
    ("changes", "what", "size"),
    [
        ({"group_size": 30, "local": "dense"}, "the largest group", 30),
        ({"groups": [list(range(13)), list(range(13, 30))], "local": "dense"}, "largest", 17),
        ({"group_size": 2, "leaders": "dense"}, "the leader level", 15),
        ({"groups": [[i] for i in range(30)], "leaders": "dense"}, "the leader level", 30),
    ],
    ids=["group-size", "explicit-groups", "leaders", "explicit-leaders"],
)
def test_dense_hierarchical_levels_are_held_to_the_dense_limit(changes, what, size, no_design):
    data = problem(post("/v1/hierarchical", _hier_body(30, **changes), max_dense_agents=12))
    assert what in data["detail"] and "FORMATION_MAX_DENSE_AGENTS" in data["detail"]
    assert data["agents"] == size and data["limit"] == 12


def test_many_dense_groups_are_held_to_one_dense_design_of_work(no_design):
    # 10 groups of 10 agents: Σ n_k³ = 10⁴ > 20³ = 8000, although each group is within 20
    data = problem(
        post("/v1/hierarchical", _hier_body(100, group_size=10, local="dense"), max_dense_agents=20)
    )
    assert "Σ n_k³" in data["detail"] and data["limit"] == 20


def test_dense_groups_within_the_limits_are_designed():
    n = 24
    r = post("/v1/hierarchical", _hier_body(n, group_size=6, local="dense"), max_dense_agents=12)
    assert r.status_code == 200, r.text
    assert r.json()["verification"]["converges"] is True


@pytest.mark.parametrize("n", [1, 2, 7, 30, 99, 100, 101, 1000, 4097])
@pytest.mark.parametrize("group_size", [None, 1, 3, 10, 64, 5000])
def test_group_sizes_without_building_the_groups_match_the_designer(n, group_size):
    built = balanced_groups(n, group_size=group_size)
    counted: dict[int, int] = {}
    for g in built:
        counted[g.size] = counted.get(g.size, 0) + 1
    sizes: dict[int, int] = {}
    for size in balanced_group_sizes(n, group_size=group_size).tolist():
        sizes[size] = sizes.get(size, 0) + 1
    assert sizes == counted


# --------------------------------------------------------------------------- S2-4 simulate, render


def _assign_with(**extras: Any) -> dict[str, Any]:
    return {**copy.deepcopy(SQUARE), **extras}


SIMULATE_CASES = [
    (
        "/v1/assign",
        _assign_with(simulate={"x0": [1.0] * 4, "t_final": 1.0, "samples": 10**9}),
        {},
        "FORMATION_MAX_SAMPLES",
    ),
    (
        "/v1/assign",
        _assign_with(simulate={"x0": [1.0] * 4, "t_final": 1.0, "samples": 30}),
        {"max_trajectory_values": 100},
        "FORMATION_MAX_TRAJECTORY_VALUES",
    ),
    ("/v1/assign", _assign_with(render="svg"), {"max_render_agents": 3}, "RENDER_AGENTS"),
    (
        "/v1/formations",
        {**PENTAGON, "render": "svg"},
        {"max_render_agents": 4},
        "FORMATION_MAX_RENDER_AGENTS",
    ),
    (
        "/v1/hierarchical",
        {**_hier_body(30), "simulate": {"x0": [1.0] * 30, "t_final": 1.0, "samples": 10}},
        {"max_trajectory_values": 299},
        "FORMATION_MAX_TRAJECTORY_VALUES",
    ),
    (
        "/v1/simulate",
        {
            "design": {"endpoint": "/v1/assign", "body": SQUARE},
            "x0": [1.0] * 4,
            "t_final": 1.0,
            "samples": 10**9,
        },
        {},
        "FORMATION_MAX_SAMPLES",
    ),
    (
        "/v1/simulate",
        {
            "design": {"endpoint": "/v1/formations", "body": PENTAGON},
            "x0": [1.0] * 5,
            "t_final": 1.0,
            "samples": 10,
            "render": "svg",
        },
        {"max_render_agents": 4},
        "FORMATION_MAX_RENDER_AGENTS",
    ),
]


@pytest.mark.parametrize(
    ("path", "body", "overrides", "setting"),
    SIMULATE_CASES,
    ids=[
        "samples",
        "values",
        "render",
        "render-formation",
        "values-hierarchical",
        "simulate-samples",
        "simulate-render",
    ],
)
def test_simulation_and_render_limits_are_checked_before_the_design(
    path, body, overrides, setting, no_design
):
    data = problem(post(path, body, **overrides))
    assert setting in data["detail"]


def test_the_trajectory_limit_counts_the_circular_target_as_an_agent(no_design):
    example = next(e for e in EXAMPLES if e.endpoint == "/v1/formations/circular").body
    n = len(example["agents"]["a"]) + int(example.get("target", False))
    body = {**example, "simulate": {"x0": [0.0] * n, "t_final": 1.0, "samples": 10}}
    data = problem(post("/v1/formations/circular", body, max_trajectory_values=10 * n - 1))
    assert f"10 samples × {n} agents" in data["detail"]


def test_within_the_limits_the_simulation_runs():
    body = _assign_with(simulate={"x0": [1.0] * 4, "t_final": 1.0, "samples": 25})
    r = post("/v1/assign", body, max_trajectory_values=100)
    assert r.status_code == 200, r.text
    assert len(r.json()["trajectory"]["times"]) == 25
