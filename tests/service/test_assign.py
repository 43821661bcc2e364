"""POST /v1/assign on the paper's examples: gains to the printed four digits, verified."""

from __future__ import annotations

import numpy as np
import pytest

from service.schemas.assign import AssignResponse
from tests import paper_data as paper
from tests.spectra import assert_same_spectrum

from .helpers import as_binary, as_wire, decode

CASES = {
    # name: (A, B, eigenvalues, V, expected F)
    "square": (
        np.zeros((4, 4)),
        np.eye(4),
        paper.SQUARE_EIG,
        paper.SQUARE_V,
        paper.SQUARE_CLOSED_LOOP,
    ),
    "square_coupled": (
        paper.COUPLED_A,
        np.eye(4),
        paper.SQUARE_EIG,
        paper.SQUARE_V,
        paper.COUPLED_F,
    ),
    "consensus_fast": (
        np.zeros((4, 4)),
        np.eye(4),
        paper.CONSENSUS_FAST_EIG,
        paper.CONSENSUS_FAST_V,
        paper.CONSENSUS_FAST_F,
    ),
    "example2": (
        np.zeros((5, 5)),
        np.eye(5),
        paper.EXAMPLE2_EIG,
        paper.EXAMPLE2_V,
        paper.EXAMPLE2_F,
    ),
    "pentagon": (
        paper.SEC7_A,
        paper.SEC7_B,
        paper.PENTAGON_EIG,
        paper.PENTAGON_V,
        paper.PENTAGON_F,
    ),
    "rigid": (paper.SEC7_A, paper.SEC7_B, paper.RIGID_EIG, paper.RIGID_V, paper.RIGID_F),
    "encircle": (
        paper.ENCIRCLE_A,
        paper.ENCIRCLE_B,
        paper.ENCIRCLE_EIG,
        paper.ENCIRCLE_V,
        paper.ENCIRCLE_F,
    ),
}


def _body(A, B, eig, V, **extra):
    return {
        "A": as_wire(A),
        "B": np.asarray(B).tolist(),
        "eigenvalues": as_wire(eig),
        "eigenvectors": as_wire(V),
        **extra,
    }


@pytest.mark.parametrize("name", sorted(CASES))
def test_paper_gain_to_four_digits(client, name):
    A, B, eig, V, F_paper = CASES[name]
    r = client.post("/v1/assign", json=_body(A, B, eig, V))
    assert r.status_code == 200, r.text
    data = r.json()
    AssignResponse.model_validate(data)
    F = decode(data["gain"])
    np.testing.assert_allclose(F, F_paper, atol=6e-4)  # the paper prints four digits
    M = decode(data["closed_loop"])
    np.testing.assert_allclose(M, A + B @ F, atol=1e-12)
    # the spectrum, recomputed independently (numpy eig on small n)
    assert_same_spectrum(np.linalg.eigvals(M), eig, atol=1e-6)
    assert data["verification"]["residual"] < 1e-12
    assert data["verification"]["converges"] is None  # no formation problem posed
    # the graph is the off-diagonal pattern of M
    edges = {(e["source"], e["target"]) for e in data["graph"]["edges"]}
    n = M.shape[0]
    expected = {(j, i) for i in range(n) for j in range(n) if i != j and abs(M[i, j]) > 1e-9}
    assert edges == expected


def test_square_graph_rooted_at_agent_3(client):
    A, B, eig, V, _ = CASES["square"]
    data = client.post("/v1/assign", json=_body(A, B, eig, V)).json()
    assert data["graph"]["roots"] == [3]
    assert data["graph"]["has_spanning_tree"] is True


def test_coupled_agents_report_the_gain_pattern(client):
    A, B, eig, V, _ = CASES["square_coupled"]
    data = client.post("/v1/assign", json=_body(A, B, eig, V)).json()
    comm = {(e["source"], e["target"]) for e in data["graph"]["communication_edges"]}
    F = decode(data["gain"])
    assert comm == {(j, i) for i in range(4) for j in range(4) if i != j and abs(F[i, j]) > 1e-9}
    # the coupling 1 → 0 is cancelled in M but agent 0 still reads agent 1 in F
    assert (1, 0) in comm
    assert (1, 0) not in {(e["source"], e["target"]) for e in data["graph"]["edges"]}


def test_real_gain_is_reported_real(client):
    A, B, eig, V, _ = CASES["example2"]
    data = client.post("/v1/assign", json=_body(A, B, eig, V)).json()
    assert data["verification"]["is_real"] is True
    assert not np.any(decode(data["gain"]).imag)


@pytest.mark.parametrize("encoding", ["json", "base64"])
def test_sparse_and_dense_outputs_decode_to_the_same_matrix(client, encoding):
    A, B, eig, V, _ = CASES["pentagon"]
    dense = client.post(
        "/v1/assign", json=_body(A, B, eig, V, output="dense", encoding=encoding)
    ).json()
    sparse = client.post(
        "/v1/assign", json=_body(A, B, eig, V, output="sparse", encoding=encoding)
    ).json()
    assert sparse["gain"]["format"] == "coo"
    AssignResponse.model_validate(dense)
    AssignResponse.model_validate(sparse)
    for key in ("gain", "closed_loop", "eigenvectors"):
        np.testing.assert_array_equal(decode(dense[key]), decode(sparse[key]))
    np.testing.assert_array_equal(decode(dense["eigenvalues"]), decode(sparse["eigenvalues"]))


def test_base64_answer_equals_json_answer_bit_for_bit(client):
    A, B, eig, V, _ = CASES["encircle"]
    as_json = client.post("/v1/assign", json=_body(A, B, eig, V)).json()
    as_b64 = client.post("/v1/assign", json=_body(A, B, eig, V, encoding="base64")).json()
    assert as_b64["gain"]["dtype"] == "complex128"
    np.testing.assert_array_equal(decode(as_json["gain"]), decode(as_b64["gain"]))


def test_binary_and_coo_inputs_give_the_json_answer(client):
    A, B, eig, V, _ = CASES["pentagon"]
    reference = decode(client.post("/v1/assign", json=_body(A, B, eig, V)).json()["gain"])
    rows, cols = np.nonzero(B)
    coo_B = {
        "format": "coo",
        "shape": [5, 5],
        "row": rows.tolist(),
        "col": cols.tolist(),
        "re": B[rows, cols].tolist(),
        "im": [0.0] * rows.size,
    }
    body = {
        "A": as_binary(A, "float64"),
        "B": coo_B,
        "eigenvalues": as_binary(eig),
        "eigenvectors": as_binary(V),
    }
    r = client.post("/v1/assign", json=body)
    assert r.status_code == 200, r.text
    np.testing.assert_array_equal(decode(r.json()["gain"]), reference)


def test_dense_format_input_is_accepted(client):
    A, B, eig, V, F_paper = CASES["square"]
    body = _body(A, B, eig, V)
    body["eigenvectors"] = {"format": "dense", **as_wire(V)}
    r = client.post("/v1/assign", json=body)
    assert r.status_code == 200, r.text
    np.testing.assert_allclose(decode(r.json()["gain"]), F_paper, atol=1e-12)


def test_jordan_line_topology(client):
    """docs/theory.md §4, §10: the line closed form is a Jordan block in the standard convention."""
    f = np.array([1.0, 2.0, -1.0, 0.5])
    n = f.size
    M = np.diag(-np.ones(n))
    M[0, 0] = 0.0
    for i in range(1, n):
        M[i, i - 1] = f[i] / f[i - 1]
    # a chain for −1 built from M itself: (M + I) v_j = v_{j-1}
    v1 = np.zeros(n)
    v1[-1] = 1.0
    chain = [v1]
    for _ in range(n - 2):
        chain.append(np.linalg.lstsq(M + np.eye(n), chain[-1], rcond=None)[0])
    V = np.column_stack([f, *chain])
    body = _body(np.zeros((n, n)), np.eye(n), [0, -1, -1, -1], V, block_sizes=[1, n - 1])
    r = client.post("/v1/assign", json=body)
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["block_sizes"] == [1, n - 1]
    np.testing.assert_allclose(decode(data["closed_loop"]), M, atol=1e-9)
    assert data["graph"]["kind"] == "line"


def test_projection_reports_the_projected_columns(client):
    # single-input line of Example 3: the achievable set for λ is Im N₁(λ)
    A = np.array([[-1.0, 0, 0], [1.0, -2.0, 0], [0, 1.0, -3.0]])
    B = np.array([[1.0], [0], [0]])
    V = np.eye(3) + 0.1
    r = client.post(
        "/v1/assign",
        json={
            "A": A.tolist(),
            "B": B.tolist(),
            "eigenvalues": [-4, -5, -6],
            "eigenvectors": V.tolist(),
        },
    )
    assert r.status_code == 422
    assert r.json()["code"] == "not_achievable"
    r = client.post(
        "/v1/assign",
        json={
            "A": A.tolist(),
            "B": B.tolist(),
            "project": True,
            "eigenvalues": [-4, -5, -6],
            "eigenvectors": V.tolist(),
        },
    )
    assert r.status_code == 200, r.text
    data = r.json()
    assert {p["column"] for p in data["projected"]} == {0, 1, 2}
    M = decode(data["closed_loop"])
    got = np.sort(np.linalg.eigvals(M).real)
    np.testing.assert_allclose(got, [-6, -5, -4], atol=1e-8)
    assert data["gain"]["re"] and len(data["gain"]["re"]) == 1  # m×n with m = 1


def test_cancelled_closed_loop_is_not_certified(client):
    """A = diag(0, 1e16): the gain cancels A and the closed loop rounds to zero (issue 18).

    The answer's residual is recomputed on the closed loop it returns, so it exceeds the
    tolerance and a note says the eigenvalues are not certified; at 1e15 they are.
    """
    V = np.array([[1.0, 0.0], [1.0, 1.0]])
    eig = np.array([0.0, -1.0])
    for big, certified in ((1e16, False), (1e15, True)):
        body = _body(np.diag([0.0, big]), np.eye(2), eig, V)
        data = client.post("/v1/assign", json=body).json()
        M = decode(data["closed_loop"])
        true_eig = np.sort(np.linalg.eigvals(M).real)
        verification = data["verification"]
        holds = np.allclose(true_eig, [-1.0, 0.0], atol=1e-9)
        assert holds is certified
        assert (verification["residual"] <= verification["tolerance"]) is certified
        assert bool(verification["notes"]) is not certified
