"""The hand-written client against the real service, in-process (``TestClient(app)``).

Numbers are checked against the paper's printed four digits and against
invariants recomputed here with numpy (closed-loop spectrum, M V = V Λ, the
edge set as the nonzero pattern of the returned closed loop).
"""

from __future__ import annotations

import asyncio

import httpx
import numpy as np
import orjson
import pytest
import scipy.sparse as sp

import formation_client as fc
from formation_client import _endpoints as ep
from formation_client import _wire
from formation_client._post import post
from tests import paper_data as paper
from tests.spectra import assert_same_spectrum

PRINTED = 5e-5  # the paper prints four decimals


def assert_printed(actual, printed) -> None:
    """Equal to the paper's numbers as printed: real and imaginary parts to four decimals."""
    actual = actual.toarray() if sp.issparse(actual) else actual
    actual, printed = np.asarray(actual, complex), np.asarray(printed, complex)
    np.testing.assert_allclose(actual.real, printed.real, atol=PRINTED, rtol=0)
    np.testing.assert_allclose(actual.imag, printed.imag, atol=PRINTED, rtol=0)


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
    "encircle": (
        paper.ENCIRCLE_A,
        paper.ENCIRCLE_B,
        paper.ENCIRCLE_EIG,
        paper.ENCIRCLE_V,
        paper.ENCIRCLE_F,
    ),
}


def _pattern(M: np.ndarray, tol: float = 1e-9) -> set[tuple[int, int]]:
    """Edges (source j, target i) for M[i, j] ≠ 0, i ≠ j — recomputed here."""
    scale = max(1.0, float(np.abs(M).max()))
    rows, cols = np.nonzero(np.abs(M) > tol * scale)
    return {(int(j), int(i)) for i, j in zip(rows, cols, strict=True) if i != j}


def _dense(M) -> np.ndarray:
    return M.toarray() if sp.issparse(M) else np.asarray(M)


@pytest.mark.parametrize("name", sorted(CASES))
def test_assign_reproduces_the_papers_gains(client, name):
    A, B, lam, V, F_paper = CASES[name]
    result = client.assign(A, B, lam, V)
    assert isinstance(result, fc.Assignment)
    F = result.gain
    assert isinstance(F, np.ndarray) and F.shape == F_paper.shape
    assert_printed(F, F_paper)
    # independent checks on the returned numbers
    M = A + B @ F
    np.testing.assert_allclose(result.closed_loop, M, atol=1e-12)
    assert np.linalg.norm(M @ V - V * lam) <= 1e-10 * np.linalg.norm(V)
    assert_same_spectrum(np.linalg.eigvals(M), lam, atol=1e-6)
    assert set(result.graph.pairs) == _pattern(M)
    assert result.verification.residual < 1e-12
    assert result.verification.converges is None  # a bare assignment poses no formation
    assert result.verification.is_real == (not np.iscomplexobj(F))


def test_square_graph_is_the_papers(client):
    result = client.assign(np.zeros((4, 4)), np.eye(4), paper.SQUARE_EIG, paper.SQUARE_V)
    g = result.graph
    assert g.roots == (3,) and g.has_spanning_tree and g.n == 4
    assert g.pairs == [(3, 0), (0, 1), (3, 1), (0, 2), (1, 2), (3, 2)]
    # weights are M[target, source] of the returned closed loop
    M = result.closed_loop
    np.testing.assert_allclose(g.weights, [M[t, s] for s, t in g.pairs])
    assert g.has_edge(3, 0) and not g.has_edge(0, 3)
    # the consensus example's gain is real and comes back as a real array
    real = client.assign(
        np.zeros((4, 4)), np.eye(4), paper.CONSENSUS_FAST_EIG, paper.CONSENSUS_FAST_V
    )
    assert real.gain.dtype == np.float64 and real.verification.is_real


def test_predicted_edges_match_the_assigned_gain(client):
    for lam, V in [(paper.SQUARE_EIG, paper.SQUARE_V), (paper.EXAMPLE2_EIG, paper.EXAMPLE2_V)]:
        predicted = client.predict_edges(lam, V)
        assert isinstance(predicted, fc.Prediction)
        M = V @ np.diag(lam) @ np.linalg.inv(V)  # Theorem 2's M = V Λ V⁻¹, here
        assert set(predicted.graph.pairs) == _pattern(M)
    # the paper's entry (2,4), 0-based 3 → 1, is present in Example 2
    assert client.predict_edges(paper.EXAMPLE2_EIG, paper.EXAMPLE2_V).graph.has_edge(3, 1)


def test_repair_reproduces_example_2(client):
    agents = (np.zeros(5), np.ones(5))  # diagonal agents a, b
    result = client.repair(
        agents,
        paper.EXAMPLE2_F,
        [(3, 1)],
        eigenvalues=paper.EXAMPLE2_EIG,
        eigenvectors=paper.EXAMPLE2_V,
    )
    assert isinstance(result, fc.Repair) and result.method == "pseudoinverse"
    assert_printed(result.gain[1], [1.8571, -1.4286, 0.8571, 0, -1.2857])
    assert result.gain[1, 3] == 0 and not result.graph.has_edge(3, 1)
    lam = np.sort(np.linalg.eigvals(result.gain).real)  # A = 0, B = I: M = F̂
    assert_printed(lam, [-4, -3, -2, -1.4286, 0])
    assert result.forbidden == ((3, 1),)
    np.testing.assert_allclose(result.change, np.linalg.norm(result.gain - paper.EXAMPLE2_F))
    assert result.verification.converges is True
    # the same call with matrices (A, B) gives the same gain
    again = client.repair(
        {"A": np.zeros((5, 5)), "B": np.eye(5)},
        paper.EXAMPLE2_F,
        [{"source": 3, "target": 1}],
        eigenvalues=paper.EXAMPLE2_EIG,
        eigenvectors=paper.EXAMPLE2_V,
    )
    np.testing.assert_allclose(again.gain, result.gain, atol=1e-12)


def test_convex_repair_takes_the_certificate_options(client):
    result = client.repair(
        (np.zeros(5), np.ones(5)),
        paper.EXAMPLE2_F,
        [(3, 1)],
        eigenvalues=paper.EXAMPLE2_EIG,
        eigenvectors=paper.EXAMPLE2_V,
        formation=np.ones(5),
        method="convex",
        certificate="lyapunov",
        alpha=0.25,
        time_limit=20.0,
    )
    assert result.method == "convex" and result.certificate is not None
    assert result.certificate["kind"] == "lyapunov"
    assert result.certificate["alpha"] == pytest.approx(0.25)
    F = _dense(result.gain)  # A = 0, B = I: M = F̂, recomputed here
    assert F[1, 3] == 0
    np.testing.assert_allclose(F @ np.ones(5), 0, atol=1e-9)
    lam = np.sort(np.linalg.eigvals(F).real)
    assert lam[-1] == pytest.approx(0, abs=1e-8) and lam[-2] <= -0.25 + 1e-6


RESULT_TYPES = {
    "/v1/assign": fc.Assignment,
    "/v1/formations": fc.FormationDesign,
    "/v1/formations/rigid": fc.FormationDesign,
    "/v1/formations/circular": fc.FormationDesign,
    "/v1/hierarchical": fc.FormationDesign,
    "/v1/topology/predict": fc.Prediction,
    "/v1/topology/eigenvalues": fc.EigenvalueChoice,
    "/v1/topology/design": fc.TopologyDesign,
    "/v1/repair": fc.Repair,
    "/v1/simulate": fc.Simulation,
    "/v1/formations/affine": fc.AffineFormation,
    "/v1/studies/link-failures": fc.LinkFailureStudy,
}


def _agent_blocks(M: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """The largest |entry| of every agent block M[i, j] (the team graph's edge test)."""
    N = offsets.size - 1
    out = np.zeros((N, N))
    for i in range(N):
        for j in range(N):
            block = M[offsets[i] : offsets[i + 1], offsets[j] : offsets[j + 1]]
            out[i, j] = np.abs(block).max()
    return out


def test_every_example_posts_back_to_its_endpoint(client):
    examples = client.examples()
    assert {e.endpoint for e in examples} == set(RESULT_TYPES)
    for example in examples:
        result = client.run_example(example)
        assert isinstance(result, RESULT_TYPES[example.endpoint]), example.name
        if isinstance(result, fc.AffineFormation):
            assert result.converges and result.verification["kernel_bound_ratio"] <= 1
        elif hasattr(result, "closed_loop"):
            M = _dense(result.closed_loop)
            offsets = (getattr(result, "structure", None) or {}).get("state_offsets")
            if offsets is not None:  # a team: the graph is between agents, M over their states
                M = _agent_blocks(M, np.asarray(offsets))
            assert set(result.graph.pairs) == _pattern(M, result.graph.tolerance), example.name
            assert result.verification.residual < 1e-8, example.name
        if isinstance(result, fc.FormationDesign):
            assert result.verification.converges is True, example.name
        if isinstance(result, fc.LinkFailureStudy):
            assert sum(result.counts.values()) == result.sets == result.total_sets
            assert result.nominal["status"] == "converges", example.name
        if isinstance(result, fc.Simulation):
            x0 = example.body["x0"]
            assert result.trajectory.times[0] == 0
            np.testing.assert_allclose(
                result.trajectory.states[0], np.asarray(x0["re"]) + 1j * np.asarray(x0["im"])
            )
    F = client.run_example("square").gain
    assert_printed(F, paper.SQUARE_CLOSED_LOOP)


def test_health(client):
    health = client.health()
    assert health.status == "ok" and health.version


# --------------------------------------------------------------------------- wire


def test_large_arrays_travel_in_binary_and_answers_come_back_binary(client):
    n = 70  # 4900 numbers ≥ the default threshold of 4096
    rng = np.random.default_rng(3)
    V = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    a = rng.uniform(-1, 1, n)
    lam = -1.0 - np.arange(n) / n
    call = ep.assign(
        ep.Options(_wire.DEFAULT_BINARY_THRESHOLD),
        A=np.diag(a),
        B=np.eye(n),
        eigenvalues=lam,
        eigenvectors=V,
        block_sizes=None,
        project=None,
        tol=None,
        output=None,
        encoding=None,
    )
    body = call.body
    assert body["eigenvectors"]["dtype"] == "complex128" and "base64" in body["eigenvectors"]
    assert body["A"]["dtype"] == "float64" and body["eigenvalues"] == lam.tolist()
    assert body["encoding"] == "base64"
    result = client.assign(np.diag(a), np.eye(n), lam, V)
    M = np.diag(a) + result.gain
    assert np.linalg.norm(M @ V - V * lam) <= 1e-9 * np.linalg.norm(V)
    # the JSON text form gives the same gain
    as_json = fc.DesignerClient(http_client=client._http, binary_threshold=10**9)
    text_body = ep.assign(
        as_json._opts,
        A=np.diag(a),
        B=np.eye(n),
        eigenvalues=lam,
        eigenvectors=V,
        block_sizes=None,
        project=None,
        tol=None,
        output=None,
        encoding=None,
    ).body
    assert isinstance(text_body["eigenvectors"]["re"], list) and "encoding" not in text_body
    np.testing.assert_allclose(
        as_json.assign(np.diag(a), np.eye(n), lam, V).gain, result.gain, atol=1e-12
    )


def test_sparse_answers_are_scipy_sparse_and_equal_the_dense_ones(client):
    dense = client.assign(np.zeros((4, 4)), np.eye(4), paper.SQUARE_EIG, paper.SQUARE_V)
    sparse = client.assign(
        np.zeros((4, 4)),
        sp.eye_array(4, format="csr"),
        paper.SQUARE_EIG,
        paper.SQUARE_V,
        output="sparse",
    )
    assert isinstance(sparse.gain, sp.csr_array) and isinstance(sparse.closed_loop, sp.csr_array)
    np.testing.assert_allclose(sparse.gain.toarray(), dense.gain, atol=1e-15)
    assert sparse.gain.nnz == np.count_nonzero(dense.gain)


def test_wire_round_trips_every_form():
    rng = np.random.default_rng(1)
    z = rng.standard_normal((3, 4)) + 1j * rng.standard_normal((3, 4))
    for threshold in (1, 10**6):  # binary and JSON text
        for arr in (z, z.real, z[0]):
            wire = orjson.loads(orjson.dumps(_wire.encode_array(arr, threshold=threshold)))
            np.testing.assert_array_equal(_wire.decode_array(wire), arr)
        S = sp.random_array((6, 5), density=0.3, rng=rng) * (1 + 2j)
        wire = orjson.loads(orjson.dumps(_wire.encode_matrix(S, threshold=threshold)))
        back = _wire.decode_matrix(wire)
        assert isinstance(back, sp.csr_array)
        np.testing.assert_array_equal(back.toarray(), S.toarray())
    assert _wire.encode_array(2.5) == 2.5
    assert _wire.encode_array(1 + 2j) == {"re": 1.0, "im": 2.0}
    assert _wire.decode_tree({"w": {"re": 1.0, "im": -1.0}}) == {"w": 1 - 1j}


def test_wire_refuses_what_is_not_numbers():
    with pytest.raises(TypeError, match=r"eigenvalues: expected numbers .* got str"):
        _wire.encode_array("0, -1", "eigenvalues")
    with pytest.raises(TypeError, match=r"block_sizes: expected integers, got dtype float64"):
        _wire.encode_ints([1.5, 2.5], "block_sizes")
    with pytest.raises(TypeError, match=r"tol: expected a number, got str"):
        _wire.encode_scalar("x", "tol")
    with pytest.raises(ValueError, match=r"binary array of shape \[3\] \(float64\) has 8 bytes"):
        _wire.decode_array({"dtype": "float64", "shape": [3], "base64": "AAAAAAAAAAA="})
    with pytest.raises(ValueError, match=r"agents: give \{'a': \.\.\., 'b': \.\.\.\}"):
        ep.agents_body({"x": [1]}, ep.Options(10))
    with pytest.raises(ValueError, match=r"agents: give a pair \(a, b\)"):
        ep.agents_body(3, ep.Options(10))
    with pytest.raises(ValueError, match=r"endpoint must be a path such as /v1/assign"):
        post(ep.Options(10), endpoint="v1/assign", body={})


# --------------------------------------------------------------------------- errors


def test_not_achievable_is_raised_with_the_columns(client):
    B = np.array([[1.0], [0.0]])  # one input: e₂ is not achievable for λ = −1
    with pytest.raises(fc.NotAchievableError, match=r"422 not_achievable: .*column") as info:
        client.assign(np.zeros((2, 2)), B, [0, -1], np.eye(2))
    err = info.value
    assert err.code == "not_achievable" and err.columns == [1] and len(err.residuals) == 1
    assert err.status_code == 422 and isinstance(err, ValueError)
    assert isinstance(err, fc.DesignError) and isinstance(err, fc.UnprocessableEntityError)


def test_ill_conditioned_is_raised_with_the_condition_number(client):
    V = np.array([[1.0, 1.0], [0.0, 1e-14]])
    with pytest.raises(fc.IllConditionedError, match=r"422 ill_conditioned: ") as info:
        client.assign(np.zeros((2, 2)), np.eye(2), [0, -1], V)
    assert info.value.condition > 1e12 and info.value.details["condition"] > 1e12


def test_invalid_input_and_schema_violations(client):
    with pytest.raises(fc.InvalidInputError, match=r"A must be square") as info:
        client.assign(np.zeros((2, 3)), np.eye(2), [0, -1], np.eye(2))
    assert info.value.code == "invalid_input"
    with pytest.raises(
        fc.RequestValidationError,
        match=r"request does not match the schema: "
        r"body\.eigenvectors: Field required",
    ) as info:
        client.post("/v1/assign", {"A": [[0.0]], "B": [[1.0]], "eigenvalues": [0.0]})
    assert info.value.errors[0]["loc"] == ["body", "eigenvectors"]
    assert not isinstance(info.value, fc.DesignError)


def test_unknown_example_is_not_found(client):
    with pytest.raises(fc.NotFoundError, match=r"404 not_found: no example named 'nope'") as info:
        client.example("nope")
    assert info.value.code == "not_found" and info.value.status_code == 404


def test_limits_become_their_own_errors(client_for):
    small = client_for(max_dense_agents=3, max_body_bytes=2048)
    with pytest.raises(
        fc.LimitExceededError, match=r"4 agents exceed the dense limit of 3"
    ) as info:
        small.assign(np.zeros((4, 4)), np.eye(4), paper.SQUARE_EIG, paper.SQUARE_V)
    assert info.value.agents == 4 and info.value.limit == 3  # problem members as attributes
    with pytest.raises(
        fc.PayloadTooLargeError, match=r"413 body_too_large: .* limit of 2048"
    ) as info:
        small.predict_edges(np.zeros(30), np.eye(30))
    assert info.value.code == "body_too_large"


# --------------------------------------------------------------------------- transport


class Script:
    """An httpx transport answering from a script of responses / exceptions, counting calls."""

    def __init__(self, *steps):
        self.steps = list(steps)
        self.calls: list[httpx.Request] = []

    def __call__(self, request: httpx.Request) -> httpx.Response:
        self.calls.append(request)
        step = self.steps.pop(0) if len(self.steps) > 1 else self.steps[0]
        if isinstance(step, Exception):
            raise step
        status, body = step
        return (
            httpx.Response(status, json=body)
            if not isinstance(body, bytes)
            else httpx.Response(status, content=body)
        )


HEALTHY = (200, {"status": "ok", "version": "9"})


def _scripted(*steps, **kwargs):
    script = Script(*steps)
    http = httpx.Client(transport=httpx.MockTransport(script), base_url="http://svc")
    return fc.DesignerClient(http_client=http, retry_backoff=0.0, **kwargs), script


def test_gets_are_retried_on_transient_statuses_and_dropped_connections():
    client, script = _scripted((503, {"detail": "busy"}), httpx.ReadError("reset"), HEALTHY)
    assert client.health().version == "9"
    assert len(script.calls) == 3
    client, script = _scripted((503, {"detail": "busy"}), max_retries=1)
    with pytest.raises(fc.ServiceUnavailableError, match=r"503 Service Unavailable: busy"):
        client.health()
    assert len(script.calls) == 2  # one try and one retry


def test_posts_are_retried_only_when_the_connection_never_opened():
    body = {"graph": {"n": 1, "edges": [], "roots": [0]}}
    client, script = _scripted(httpx.ConnectError("refused"), (200, body))
    assert client.predict_edges([0.0], [[1.0]]).graph.n == 1
    assert len(script.calls) == 2
    client, script = _scripted(httpx.ReadTimeout("slow"), (200, body))
    with pytest.raises(fc.APITimeoutError, match=r"POST /v1/topology/predict: timed out"):
        client.predict_edges([0.0], [[1.0]])
    assert len(script.calls) == 1  # may have reached the server: never repeated
    client, script = _scripted((503, {"detail": "busy"}), (200, body))
    with pytest.raises(fc.ServiceUnavailableError):
        client.predict_edges([0.0], [[1.0]])
    assert len(script.calls) == 1


def test_retry_after_is_honoured_up_to_the_cap():
    client, _ = _scripted(HEALTHY)
    late = httpx.Response(429, headers={"retry-after": "3"})
    assert client._delay(0, late) == 3.0
    assert client._delay(0, httpx.Response(429, headers={"retry-after": "999"})) == 8.0
    assert client._delay(2) == 0.0  # retry_backoff=0
    with pytest.raises(ValueError, match=r"max_retries must be ≥ 0, got -1"):
        fc.DesignerClient(max_retries=-1)


@pytest.mark.parametrize(
    ("status", "cls"),
    [
        (400, fc.BadRequestError),
        (401, fc.AuthenticationError),
        (403, fc.PermissionDeniedError),
        (404, fc.NotFoundError),
        (405, fc.MethodNotAllowedError),
        (409, fc.ConflictError),
        (413, fc.PayloadTooLargeError),
        (422, fc.UnprocessableEntityError),
        (429, fc.RateLimitError),
        (418, fc.APIStatusError),
        (500, fc.InternalServerError),
        (502, fc.InternalServerError),
        (503, fc.ServiceUnavailableError),
    ],
)
def test_one_exception_class_per_status(status, cls):
    client, _ = _scripted((status, {"detail": "nope"}), max_retries=0)
    with pytest.raises(cls, match=rf"^{status} .*: nope$") as info:
        client.health()
    assert type(info.value) is cls and info.value.status_code == status
    assert info.value.detail == "nope" and info.value.code is None


@pytest.mark.parametrize(
    ("code", "cls"),
    [
        ("design_error", fc.DesignError),
        ("infeasible", fc.InfeasibleDesignError),
        ("solver_failed", fc.SolverError),
        ("something_new", fc.DesignError),
    ],
)
def test_problem_codes_map_to_the_designers_error_names(code, cls):
    problem = {
        "type": f"urn:formation-designer:{code}",
        "title": "t",
        "status": 422,
        "detail": "the edges (0, 1) and (1, 0) conflict",
        "code": code,
        "constraints": ["zero (0, 1)"],
    }
    client, _ = _scripted((422, problem), max_retries=0)
    with pytest.raises(cls, match=rf"422 {code}: the edges \(0, 1\) and \(1, 0\) conflict") as e:
        client.health()
    assert type(e.value) is cls and e.value.details == {"constraints": ["zero (0, 1)"]}
    assert e.value.constraints == ["zero (0, 1)"]


def test_unreadable_answers_raise_response_errors():
    client, _ = _scripted((200, b"<html>"))
    with pytest.raises(fc.APIResponseError, match=r"GET /health: the answer is not JSON"):
        client.health()
    client, _ = _scripted((200, {"unexpected": True}))
    with pytest.raises(fc.APIResponseError, match=r"GET /health: unexpected answer \(KeyError"):
        client.health()


def test_a_closed_port_is_a_connection_error_after_the_retries():
    import socket

    with socket.socket() as s:  # a loopback port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with fc.DesignerClient(f"http://127.0.0.1:{port}", retry_backoff=0.0) as client:
        with pytest.raises(
            fc.APIConnectionError,
            match=r"GET /health: could not reach the "
            r"service \(ConnectError",
        ):
            client.health()


def test_api_key_is_sent_as_a_bearer_token():
    client, script = _scripted(HEALTHY, api_key="s3cret")
    client.health()
    assert script.calls[0].headers["authorization"] == "Bearer s3cret"
    assert str(script.calls[0].url) == "http://svc/health"


# --------------------------------------------------------------------------- async


def test_async_client_runs_the_same_endpoints_in_process(app):
    async def main():
        transport = httpx.ASGITransport(app=app)
        async with httpx.AsyncClient(transport=transport, base_url="http://testserver") as http:
            client = fc.AsyncDesignerClient(http_client=http)
            health, square, predicted = await asyncio.gather(
                client.health(),
                client.assign(np.zeros((4, 4)), np.eye(4), paper.SQUARE_EIG, paper.SQUARE_V),
                client.predict_edges(paper.SQUARE_EIG, paper.SQUARE_V),
            )
            repaired = await client.run_example("repair_example2")
            names = [e.name for e in await client.examples()]
            with pytest.raises(fc.NotAchievableError) as info:
                await client.assign(np.zeros((2, 2)), [[1.0], [0.0]], [0, -1], np.eye(2))
            with pytest.raises(fc.NotFoundError):
                await client.example("nope")
            await client.aclose()  # does not close the injected client
            assert not http.is_closed
            return health, square, predicted, repaired, names, info.value

    health, square, predicted, repaired, names, err = asyncio.run(main())
    assert health.status == "ok" and "square" in names
    assert_printed(square.gain, paper.SQUARE_CLOSED_LOOP)
    assert set(predicted.graph.pairs) == set(square.graph.pairs)
    assert_printed(repaired.gain[1], [1.8571, -1.4286, 0.8571, 0, -1.2857])
    assert err.columns == [1]


def test_async_retries_connection_errors():
    async def main():
        script = Script(httpx.ConnectError("refused"), HEALTHY)
        async with httpx.AsyncClient(
            transport=httpx.MockTransport(script), base_url="http://svc"
        ) as http:
            client = fc.AsyncDesignerClient(http_client=http, retry_backoff=0.0)
            return await client.health(), len(script.calls)

    health, calls = asyncio.run(main())
    assert health.version == "9" and calls == 2


# --------------------------------------------------------------------------- live


@pytest.mark.live
def test_against_a_real_uvicorn_over_a_socket(live_server):
    with fc.DesignerClient(live_server, timeout=30) as client:
        assert client.health().status == "ok"
        result = client.assign(paper.SEC7_A, paper.SEC7_B, paper.PENTAGON_EIG, paper.PENTAGON_V)
        assert_printed(result.gain, paper.PENTAGON_F)
        with pytest.raises(fc.NotFoundError):
            client.example("nope")

    async def main():
        async with fc.AsyncDesignerClient(live_server) as client:
            return await client.run_example("square")

    assert_printed(asyncio.run(main()).gain, paper.SQUARE_CLOSED_LOOP)


# --------------------------------------------------------------------------- in-process


def test_local_clients_run_the_service_in_this_process():
    with fc.DesignerClient.local() as client:
        result = client.assign(paper.SEC7_A, paper.SEC7_B, paper.PENTAGON_EIG, paper.PENTAGON_V)
        assert_printed(result.gain, paper.PENTAGON_F)
        transport = client._http._transport
        assert isinstance(transport, fc.InProcessTransport)
    assert transport._portal_cm is None  # closing the client shut the service down

    async def main():
        async with fc.AsyncDesignerClient.local() as client:
            return await client.run_example("consensus_fast")

    assert_printed(asyncio.run(main()).gain, paper.CONSENSUS_FAST_F)


def test_in_process_transport_serves_a_plain_httpx_client():
    with httpx.Client(transport=fc.InProcessTransport(), base_url="http://local") as http:
        assert http.get("/health").json()["status"] == "ok"
        answer = http.post(
            "/v1/topology/predict",
            json={"eigenvalues": [0.0, -1.0], "eigenvectors": [[1.0, 0.0], [1.0, 1.0]]},
        )
        assert answer.status_code == 200
        # M = V diag(0, −1) V⁻¹ = [[0, 0], [1, −1]]: agent 1 uses agent 0
        assert [(e["source"], e["target"]) for e in answer.json()["graph"]["edges"]] == [(0, 1)]


# --------------------------------------------------------------------------- formations

SEC7 = (np.diag(paper.SEC7_A).copy(), np.diag(paper.SEC7_B).copy())  # diagonal agents (a, b)


def _check_problem1(result, f) -> None:
    """M f = 0, 0 simple, every other eigenvalue Re < 0 — recomputed with numpy (small n)."""
    M = _dense(result.closed_loop)
    assert np.linalg.norm(M @ f) <= 1e-10 * np.linalg.norm(M) * np.linalg.norm(f)
    lam = np.linalg.eigvals(M)
    lam = lam[np.argsort(np.abs(lam))]
    assert abs(lam[0]) < 1e-8 and np.all(lam[1:].real < -1e-6)
    assert result.verification.converges is True


def test_formation_custom_reproduces_the_pentagon(client):
    result = client.formation(
        SEC7,
        paper.W5,
        topology="custom",
        eigenvalues=paper.PENTAGON_EIG,
        eigenvectors=paper.PENTAGON_V,
    )
    assert isinstance(result, fc.FormationDesign) and result.problem == "scalable"
    assert_printed(result.gain, paper.PENTAGON_F)
    _check_problem1(result, paper.W5)
    np.testing.assert_allclose(result.formation, paper.W5)


def test_formation_star_is_sparse_and_converges(client):
    result = client.formation(SEC7, paper.W5, margin=2.0)
    assert isinstance(result.gain, sp.csr_array) and result.topology == "star"
    assert result.graph.kind == "star" and result.graph.roots == (0,)
    A, B = np.diag(SEC7[0]), np.diag(SEC7[1])
    np.testing.assert_allclose(
        result.closed_loop.toarray(), A + B @ result.gain.toarray(), atol=1e-12
    )
    _check_problem1(result, paper.W5)
    lam = np.sort(np.linalg.eigvals(result.closed_loop.toarray()).real)
    np.testing.assert_allclose(lam, [-2, -2, -2, -2, 0], atol=1e-9)
    assert result.verification.margin == pytest.approx(2.0)


def test_rigid_formation_reproduces_section_vii(client):
    result = client.rigid_formation(SEC7, paper.W5, 5.0, eigenvalues=paper.RIGID_EIG)
    assert result.problem == "rigid"
    assert_printed(result.gain, paper.RIGID_F)
    M = _dense(result.closed_loop)
    # two zero eigenvalues with eigenvectors 1 and f (eq. (2rooted)); the others stable
    assert np.linalg.norm(M @ np.ones(5)) < 1e-10 and np.linalg.norm(M @ paper.W5) < 1e-10
    assert result.graph.source_components == ((0,), (1,))  # 2-rooted: leaders 0 and 1


def test_circular_motion_reproduces_target_encircling(client):
    result = client.circular_motion(
        SEC7, paper.W5, 1.0, target=True, eigenvalues=paper.ENCIRCLE_EIG
    )
    assert result.problem == "circular" and result.graph.n == 6
    assert_printed(result.gain, paper.ENCIRCLE_F)
    M = _dense(result.closed_loop)
    f = np.append(paper.W5, 0)
    np.testing.assert_allclose(M @ f, 1j * f, atol=1e-10)  # eigenvalue j·b with eigenvector f
    assert np.linalg.norm(M @ np.ones(6)) < 1e-10
    assert result.graph.roots == (5,)  # the target is the root


def test_hierarchical_decagon_converges(client):
    body = client.example("hierarchical_decagon").body
    f = np.asarray(body["formation"]["re"]) + 1j * np.asarray(body["formation"]["im"])
    a, b = np.asarray(body["agents"]["a"]), np.asarray(body["agents"]["b"])
    result = client.hierarchical(
        (a, b), f, groups=[[0, 1, 2, 3, 4], [5, 6, 7, 8, 9]], local="star", leaders="star"
    )
    assert isinstance(result.gain, sp.csr_array) and result.topology == "hierarchical"
    _check_problem1(result, f)
    assert result.graph.roots == (0,)
    with pytest.raises(ValueError, match=r"hierarchical: agents must be diagonal"):
        client.hierarchical({"A": np.eye(2), "B": np.eye(2)}, [1, 2])


def test_choose_eigenvalues_meets_the_requested_zero(client):
    V = paper.EXAMPLE2_V
    result = client.choose_eigenvalues(
        (np.zeros(5), np.ones(5)), V, zero_edges=[(3, 1)], objective="gain", margin=1.0
    )
    assert isinstance(result, fc.EigenvalueChoice) and result.zero_edges == ((3, 1),)
    lam = result.eigenvalues
    # docs/theory.md §6: c_(1,3) = (0, −0.5, 0, 0, 0.5), so the zero forces λ₁ = λ₄
    assert lam[0] == pytest.approx(0, abs=1e-9) and lam[1] == pytest.approx(lam[4], abs=1e-6)
    assert np.all(np.asarray(lam[1:]).real <= -1.0 + 1e-6)
    M = V @ np.diag(lam) @ np.linalg.inv(V)  # A = 0, B = I: F = M, recomputed here
    np.testing.assert_allclose(_dense(result.gain), M, atol=1e-8)
    assert abs(M[1, 3]) < 1e-8 and not result.graph.has_edge(3, 1)


def test_design_topology_avoids_the_forbidden_edge(client):
    result = client.design_topology(
        (np.zeros(5), np.ones(5)), np.ones(5), forbidden_edges=[(3, 1)], alpha=0.5
    )
    assert isinstance(result, fc.TopologyDesign)
    M = _dense(result.closed_loop)
    assert abs(M[1, 3]) <= 1e-9 * max(1.0, np.abs(M).max())
    _check_problem1(result, np.ones(5))
    assert np.linalg.eigvals(M).real.max() < 1e-8
    assert np.sort(np.linalg.eigvals(M).real)[-2] <= -0.5 + 1e-6  # the certified decay rate


def test_simulate_matches_an_independent_integration(client):
    from scipy.integrate import solve_ivp

    design = (
        "/v1/formations",
        {
            "agents": {"a": SEC7[0].tolist(), "b": SEC7[1].tolist()},
            "formation": {"re": paper.W5.real.tolist(), "im": paper.W5.imag.tolist()},
            "topology": "custom",
            "eigenvalues": paper.PENTAGON_EIG.tolist(),
            "eigenvectors": {
                "re": paper.PENTAGON_V.real.tolist(),
                "im": paper.PENTAGON_V.imag.tolist(),
            },
        },
    )
    x0 = np.array([1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j])
    sim = client.simulate(design, x0, 6.0, samples=61)
    assert isinstance(sim, fc.Simulation)
    tr = sim.trajectory
    assert tr.states.shape == (61, 5) and tr.times[-1] == pytest.approx(6.0)
    M = _dense(client.post(*design).closed_loop)
    ref = solve_ivp(
        lambda _t, y: M @ y,
        (0, 6),
        x0.astype(complex),
        method="DOP853",
        t_eval=tr.times,
        rtol=1e-12,
        atol=1e-12,
    )
    np.testing.assert_allclose(tr.states, ref.y.T, atol=1e-8)
    # Problem 1: x(t) → (wᵀ x0) f, and the final state is close to span{f}
    assert tr.target_distance < 1e-2 and tr.problem == "scalable"
    with pytest.raises(ValueError, match=r"design: give the request that makes it"):
        client.simulate("nothing", x0, 1.0)


def test_design_methods_simulate_and_render_on_request(client):
    x0 = [1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j]
    result = client.formation(
        SEC7, paper.W5, simulate={"x0": x0, "t_final": 8.0, "samples": 41}, render="svg"
    )
    assert result.trajectory is not None and result.trajectory.states.shape == (41, 5)
    np.testing.assert_allclose(result.trajectory.states[0], x0)
    assert "<svg" in result.svg["graph"] and "<svg" in result.svg["trajectory"]
    with pytest.raises(ValueError, match=r"simulate: give \{'x0': positions, 't_final': T\}"):
        client.formation(SEC7, paper.W5, simulate={"x0": x0})


def test_a_simulation_reads_like_the_librarys_trajectory(client):
    """One API: what ``designer.simulate`` returns is read the same way on ``client.simulate``'s
    answer (``simulation.states`` is ``simulation.trajectory.states``), with the same numbers."""
    import copy
    import dataclasses
    import pickle

    import designer

    x0 = np.array([1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j])
    request = ("/v1/formations", {"agents": {"a": SEC7[0].tolist(), "b": SEC7[1].tolist()},
                                  "formation": {"re": paper.W5.real.tolist(),
                                                "im": paper.W5.imag.tolist()}})  # fmt: skip
    remote = client.simulate(request, x0, 6.0, samples=31)
    local = designer.simulate(designer.formation(SEC7, paper.W5), x0, 6.0, samples=31)
    fields = [f.name for f in dataclasses.fields(local) if f.name not in ("metrics", "formation")]
    for name in fields:
        ours, theirs = getattr(remote, name), getattr(local, name)
        if isinstance(theirs, np.ndarray):
            np.testing.assert_allclose(ours, theirs, atol=1e-9, err_msg=name)
        elif isinstance(theirs, float):
            assert ours == pytest.approx(theirs, rel=1e-6, abs=1e-12), name
        else:
            assert ours == theirs, name
    assert remote.states is remote.trajectory.states
    with pytest.raises(AttributeError):
        _ = remote.no_such_field
    again = pickle.loads(pickle.dumps(remote))
    np.testing.assert_array_equal(again.states, remote.states)
    assert copy.copy(remote).trajectory is remote.trajectory
