"""Numerical honesty under adversarial input (issue 8, item 2).

Every call below either raises a :class:`designer.DesignError` that says why,
or returns a design whose claims are *true on the returned numbers*.  The
claims are recomputed here independently of the designer:

- the closed loop ``A + B F`` is rebuilt from the returned gain in 40-digit
  mpmath arithmetic (exact for the float data), and the returned
  ``closed_loop`` must equal it;
- its spectrum is computed by mpmath's QR algorithm at 40 digits, which is
  trustworthy where a double-precision ``eig`` is not (Jordan blocks: a
  block of size ``k`` moves by about ``(10⁻⁴⁰)^{1/k}``, not ``(10⁻¹⁶)^{1/k}``);
- ``converges=True`` (Problem 1) then means: ``‖M f‖ ≤ tol ‖M‖ ‖f‖``, exactly
  one eigenvalue at 0 and every other with ``Re λ ≤ −margin/2`` (the claimed
  margin, less the eigenvalue-shift allowance the custom path certifies);
  Problems 2 and 3 likewise with their marginal modes;
- the reported residuals must not under-state the recomputed ones, the
  reported eigenvalues must be the spectrum, the reported graph the pattern of
  the closed loop, a reported left eigenvector must be one;
- nothing returned is NaN or infinite, and a ``converges=False`` carries a note
  that says why;
- a raised error is a ``DesignError`` with a message and JSON-serialisable
  details (the service puts them in problem+json); any other exception,
  including a numpy warning (``-W error``), fails the test.

Inputs: nearly dependent eigenvectors, eigenvalues clustered within 1e-10,
formations with entries from 1e-300 to 1e300 (and mixed magnitudes), input
gains ``b`` down to subnormal, badly scaled ``A``.  Examples are bounded so
that the whole module runs in well under a minute.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any

import mpmath
import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import Phase, assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import linear_sum_assignment

from designer import (
    Assignment,
    DesignError,
    IllConditionedError,
    InvalidInputError,
    assign,
    circular_motion,
    formation,
    predict_edges,
    rigid_formation,
)
from designer.design import FormationDesign

DPS = 40
#: the 40-digit checks make shrinking slow; a failure is reported as first found
NO_SHRINK = (Phase.explicit, Phase.reuse, Phase.generate)
EPS = float(np.finfo(float).eps)
KNOWN_CODES = {
    "design_error",
    "invalid_input",
    "not_achievable",
    "ill_conditioned",
    "infeasible",
    "solver_failed",
}


# ---------------------------------------------------------------------------
# independent arithmetic (mpmath at 40 digits)


def dense(x: Any) -> np.ndarray:
    return np.asarray(x.toarray() if sp.issparse(x) else x)


def mp_matrix(X: np.ndarray) -> mpmath.matrix:
    X = np.atleast_2d(np.asarray(X, dtype=np.complex128))
    return mpmath.matrix([[mpmath.mpc(complex(z)) for z in row] for row in X])


def mp_vector(x: np.ndarray) -> mpmath.matrix:
    return mpmath.matrix([mpmath.mpc(complex(z)) for z in np.asarray(x, dtype=np.complex128)])


def mp_fro(X: mpmath.matrix) -> mpmath.mpf:
    return mpmath.sqrt(mpmath.fsum(abs(X[i, j]) ** 2 for i in range(X.rows) for j in range(X.cols)))


def mp_max(X: mpmath.matrix) -> mpmath.mpf:
    return max(abs(X[i, j]) for i in range(X.rows) for j in range(X.cols))


def exact_closed_loop(A: np.ndarray, B: np.ndarray, F: np.ndarray) -> mpmath.matrix:
    """``A + B F`` of the float arrays at ``DPS`` digits: the closed loop the gain really gives."""
    with mpmath.workdps(DPS):
        return mp_matrix(A) + mp_matrix(B) * mp_matrix(F)


def mp_eigenvalues(M: mpmath.matrix) -> np.ndarray:
    with mpmath.workdps(DPS):
        values = mpmath.eig(M, left=False, right=False)
    return np.array([complex(v) for v in values], dtype=np.complex128)


def to_float(x: mpmath.mpf) -> float:
    """An mpf as a float, saturating instead of overflowing."""
    try:
        return float(x)
    except OverflowError:  # pragma: no cover - mpmath saturates already
        return math.inf


def matched_distance(got: np.ndarray, want: np.ndarray) -> float:
    """Largest distance in the best one-to-one matching of two spectra."""
    cost = np.abs(np.asarray(got)[:, None] - np.asarray(want)[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].max()) if rows.size else 0.0


# ---------------------------------------------------------------------------
# checks of what the designer returned


def check_error(err: DesignError) -> None:
    """A refusal must say why, with a stable code and JSON-friendly details."""
    assert isinstance(err, DesignError)
    assert err.code in KNOWN_CODES
    assert isinstance(err.message, str) and len(err.message) > 20, err.message
    json.dumps(err.to_dict())  # inf is allowed: a singular matrix has condition ∞


def outcome(call: Callable[[], Any]) -> Any:
    """Run ``call``; a DesignError is checked and returned as None, anything else propagates."""
    try:
        return call()
    except DesignError as err:
        check_error(err)
        return None


def assert_finite(*arrays: Any) -> None:
    for x in arrays:
        if x is None:
            continue
        data = x.data if sp.issparse(x) else np.asarray(x)
        assert np.all(np.isfinite(data)), "a returned array holds NaN or inf"


def check_verification_fields(design: FormationDesign) -> None:
    v = design.verification
    assert_finite(design.gain, design.closed_loop, design.eigenvalues, design.formation)
    assert_finite(design.eigenvectors, v.left_eigenvector)
    assert not math.isnan(v.margin)
    assert math.isfinite(v.residual) and v.residual >= 0
    assert math.isfinite(v.formation_residual) and v.formation_residual >= 0
    if v.condition is not None:
        assert math.isfinite(v.condition)
    if not v.converges:
        assert v.notes, "converges=False without a note saying why"
    if v.is_real:
        assert not np.iscomplexobj(dense(design.gain))


def check_graph(graph: Any, closed_loop: np.ndarray) -> None:
    """The reported edges are exactly the entries above the docs/theory.md §1 zero threshold."""
    M = np.asarray(closed_loop)
    thr = graph.tolerance * max(1.0, float(np.abs(M).max()))
    mask = np.abs(M) > thr
    np.fill_diagonal(mask, False)
    rows, cols = np.nonzero(mask)
    assert set(graph.edges) == set(zip(cols.tolist(), rows.tolist(), strict=True))


def ratio(numerator: mpmath.mpf, denominator: mpmath.mpf) -> float:
    """``numerator / denominator`` with 0/0 = 0 (an all-zero closed loop has no residual)."""
    if numerator == 0:
        return 0.0
    return to_float(numerator / denominator) if denominator != 0 else math.inf


def check_left_eigenvector(
    w: np.ndarray | None, M: mpmath.matrix, mode: np.ndarray, tol: float
) -> None:
    """``wᵀ M = 0`` and ``wᵀ mode = 1`` to √tol (``mode``: f, or 1 for Problem 3's centre)."""
    if w is None:
        return
    with mpmath.workdps(DPS):
        wm = mp_vector(w)
        row = wm.T * M
        assert ratio(mpmath.norm(row), mp_fro(M) * mpmath.norm(wm)) <= 1.01 * math.sqrt(tol)
        inner = (wm.T * mp_vector(mode))[0]
        assert to_float(abs(inner - 1)) <= 1e-8


def check_rounding(
    M: mpmath.matrix, returned: np.ndarray, A: np.ndarray, B: np.ndarray, F: np.ndarray
) -> None:
    """The returned closed loop is ``A + B F`` of the returned gain, up to its rounding.

    Entrywise ``|fl(A + B F) − (A + B F)| ≤ γ (|A| + |B| |F|)`` with ``γ = (m + 2) eps``
    (floating-point sums of ``m + 1`` terms); the exact ``A + B F`` is ``M``.
    """
    m = B.shape[1]
    with np.errstate(over="ignore"):
        bound = (m + 2) * EPS * (np.abs(A) + np.abs(B) @ np.abs(F)) * 4
    with mpmath.workdps(DPS):
        for i in range(M.rows):
            for j in range(M.cols):
                gap = to_float(abs(M[i, j] - mpmath.mpc(complex(returned[i, j]))))
                assert gap <= bound[i, j] + 1e-300, (i, j, gap, bound[i, j])


def check_design(design: FormationDesign) -> np.ndarray:
    """Recompute every claim of a formation design; returns the exact spectrum."""
    assert isinstance(design, FormationDesign)
    check_verification_fields(design)
    v = design.verification
    A, B = design.agents.dense()
    F = dense(design.gain)
    M = exact_closed_loop(A, B, F)
    returned = dense(design.closed_loop)
    check_rounding(M, returned, A, B, F)
    with mpmath.workdps(DPS):
        size = mp_fro(M)
        scale = max(1.0, to_float(mp_max(M)))
    check_graph(design.graph, returned)
    spectrum = mp_eigenvalues(M)
    if not v.converges:
        return spectrum
    f = np.asarray(design.formation, dtype=np.complex128)
    fm = mp_vector(f / np.abs(f).max())
    n = f.size
    with mpmath.workdps(DPS):
        Mf = M * fm
        # docs/theory.md §1's convention: relative to max(1, ‖M‖) (a closed loop that is all zeros,
        # like two leaders alone, has no meaningful relative residual)
        size = max(size, mpmath.mpf(1))
        denominator = size * mpmath.norm(fm)
    margin = v.margin
    assert margin > 0
    shift = float(design.extras.get("eigenvalue_shift_bound", 0.0))
    zero_tol = 1e-8 * scale
    if design.problem == "scalable":
        res = ratio(mpmath.norm(Mf), denominator)
        assert res <= max(v.tolerance, 1e-13) * 1.01 + 1e-14, res
        marginal = [0.0]
    elif design.problem == "rigid":
        with mpmath.workdps(DPS):
            ones = mp_vector(np.ones(n))
            res = max(
                ratio(mpmath.norm(Mf), denominator),
                ratio(mpmath.norm(M * ones), size * mpmath.sqrt(n)),
            )
        assert res <= max(v.tolerance, 1e-13) * 1.01 + 1e-14, res
        assert design.graph.is_k_rooted(design.extras["leaders"])
        marginal = [0.0, 0.0]
    else:
        mu = 1j * float(design.extras["rate"])
        with mpmath.workdps(DPS):
            ones = mp_vector(np.ones(n))
            res = max(
                ratio(mpmath.norm(Mf - mpmath.mpc(mu) * fm), denominator),
                ratio(mpmath.norm(M * ones), size * mpmath.sqrt(n)),
            )
        assert res <= max(v.tolerance, 1e-13) * 1.01 + 1e-14, res
        marginal = [0.0, mu]
    rest = list(spectrum)
    for target in marginal:
        k = int(np.argmin(np.abs(np.asarray(rest) - target)))
        assert abs(rest[k] - target) <= zero_tol + 1e-6 * abs(target), (rest[k], target)
        rest.pop(k)
    if rest:
        worst = float(np.max(np.real(rest)))
        # the claimed margin, less at most half of it (the certified eigenvalue shift)
        assert worst <= -0.5 * margin + 1e-12 * scale, (worst, margin, spectrum)
        assert worst < 0
    # the reported eigenvalues are the spectrum (up to the certified shift)
    reported = np.asarray(design.eigenvalues, dtype=np.complex128)
    if reported.size == n:
        allowed = max(1e-6 * scale, 2.0 * shift) + 1e-7 * max(1.0, margin)
        assert matched_distance(spectrum, reported) <= allowed
    # Problem 3 reports the centre's left eigenvector (c = wᵀ x(0) multiplies 1)
    mode = np.ones(n) if design.problem == "circular" else f
    check_left_eigenvector(v.left_eigenvector, M, mode, v.tolerance)
    return spectrum


def check_assignment(result: Assignment, A: np.ndarray, B: np.ndarray) -> None:
    """Residual, closed loop, graph and spectrum of an Assignment, recomputed at 40 digits."""
    assert_finite(result.gain, result.closed_loop, result.eigenvalues, result.eigenvectors)
    assert math.isfinite(result.residual) and math.isfinite(result.condition)
    assert result.condition <= 1e12
    F = np.asarray(result.gain)
    if result.is_real:
        assert not np.iscomplexobj(F)
    V = np.asarray(result.eigenvectors)
    lam = np.asarray(result.eigenvalues)
    M = exact_closed_loop(A, B, F)
    check_rounding(M, np.asarray(result.closed_loop), A, B, F)
    with mpmath.workdps(DPS):
        scale_M = max(1.0, to_float(mp_max(M)))
        # eigenvectors are defined up to scale (one scale per Jordan block): normalise each
        # block's columns to unit magnitude, as the documented residual does
        Vm = mp_matrix(V)
        start = 0
        for size_k in result.block_sizes:
            block = range(start, start + size_k)
            peak = max(abs(Vm[i, k]) for i in range(Vm.rows) for k in block)
            for k in block:
                for i in range(Vm.rows):
                    Vm[i, k] /= peak
            start += size_k
        J = mp_matrix(result.jordan)
        R = M * Vm - Vm * J
        denominator = (mp_fro(mp_matrix(A)) + mp_fro(mp_matrix(B)) * mp_fro(mp_matrix(F))) * mp_fro(
            Vm
        )
        true_residual = ratio(mp_fro(R), denominator)
        # the reported residual does not under-state the true one (beyond rounding)
        assert true_residual <= 2.0 * result.residual + 64 * EPS * V.shape[0], (
            true_residual,
            result.residual,
        )
        if all(s == 1 for s in result.block_sizes):
            # Bauer–Fike: V⁻¹ M V = Λ + G with ‖G‖₂ ≤ ‖V⁻¹‖₂ ‖R‖₂, and Λ is normal
            Vinv = mpmath.inverse(Vm)
            bound = to_float(mp_fro(Vinv) * mp_fro(R))
    check_graph(result.graph, np.asarray(result.closed_loop))
    if all(s == 1 for s in result.block_sizes):
        spectrum = mp_eigenvalues(M)
        assert matched_distance(spectrum, lam) <= 1.01 * bound + 1e-30 * scale_M, (
            spectrum,
            lam,
            bound,
        )


# ---------------------------------------------------------------------------
# adversarial inputs

unit_complex = st.tuples(st.floats(-1, 1, allow_nan=False), st.floats(-1, 1, allow_nan=False)).map(
    lambda p: complex(*p)
)


def power_of_ten(lo: int, hi: int) -> st.SearchStrategy[float]:
    return st.integers(lo, hi).map(lambda k: 10.0**k)


@st.composite
def formations(
    draw: Any, n: int, *, zeros: bool = True, scale: tuple[int, int] = (-300, 300)
) -> np.ndarray:
    """Formation vectors: uniformly tiny or huge, mixed magnitudes, near-duplicates, zeros.

    ``scale`` bounds the decimal exponents (of the whole vector and of each entry).
    """
    lo, hi = scale
    base = np.exp(2j * np.pi * np.arange(n) / n) * (1 + 0.3 * np.arange(n) / n)
    base = base + np.array([0.2 * draw(unit_complex) for _ in range(n)])
    mode = draw(st.sampled_from(["uniform", "mixed", "near", "zeros" if zeros else "uniform"]))
    if mode == "uniform":
        return base * draw(power_of_ten(lo, hi))
    if mode == "mixed":
        return base * np.array([draw(power_of_ten(max(lo, -150), min(hi, 150))) for _ in range(n)])
    if mode == "near":
        i, j = draw(st.permutations(range(n)))[:2]
        out = base.copy()
        out[j] = out[i] * (1 + draw(power_of_ten(-16, -8)))
        return out * draw(power_of_ten(max(lo, -150), min(hi, 150)))
    out = base.copy()
    out[draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=n - 1))] = 0.0
    return out


@st.composite
def diagonal_agents(draw: Any, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``a`` moderate or badly scaled; ``b`` moderate, near zero (to subnormal) or zero."""
    a = np.array([draw(st.floats(-5, 5, allow_nan=False)) for _ in range(n)])
    b = np.array([draw(st.floats(0.2, 3)) * draw(st.sampled_from([-1, 1])) for _ in range(n)])
    a_mode = draw(st.sampled_from(["moderate", "scaled", "huge"]))
    if a_mode == "scaled":
        a = a * np.array([draw(power_of_ten(-150, 8)) for _ in range(n)])
    elif a_mode == "huge":
        a[draw(st.integers(0, n - 1))] = draw(st.sampled_from([-1, 1])) * draw(
            power_of_ten(12, 300)
        )
    b_mode = draw(st.sampled_from(["moderate", "tiny", "subnormal", "scaled"]))
    k = draw(st.integers(0, n - 1))
    if b_mode == "tiny":
        b[k] *= draw(power_of_ten(-300, -100))
    elif b_mode == "subnormal":
        b[k] = draw(st.sampled_from([5e-324, -1e-310, 2.0**-1050, 0.0]))
    elif b_mode == "scaled":
        b = b * draw(power_of_ten(-150, 150))
    return a, b


@st.composite
def clustered_eigenvalues(draw: Any, count: int) -> np.ndarray:
    """Stable eigenvalues, possibly clustered within 1e-10 (or equal), real or complex."""
    centre = -draw(power_of_ten(-3, 3)) * draw(st.floats(0.5, 2))
    spread = draw(st.sampled_from([0.0, 1e-13, 1e-10, 1e-6, 1.0]))
    lam = centre - spread * np.arange(count)
    if draw(st.booleans()):
        lam = lam + 1j * draw(st.floats(-2, 2)) * abs(centre)
    return lam.astype(np.complex128)


@st.composite
def nearly_dependent(draw: Any, n: int) -> np.ndarray:
    """An n×n eigenvector matrix with two columns within ε of each other (ε down to 1e-16)."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    eps = draw(st.sampled_from([0.0, 1e-16, 1e-13, 1e-10, 1e-7, 1e-4, 1e-1]))
    i, j = draw(st.permutations(range(n)))[:2]
    V[:, j] = V[:, i] + eps * V[:, j]
    return V


# ---------------------------------------------------------------------------
# assign


@settings(max_examples=40, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(2, 6))
def test_assign_is_honest(data, n):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    kind = data.draw(st.sampled_from(["diag", "full", "tall"]))
    a_scale = data.draw(st.sampled_from([1.0, 1e-150, 1e8, 1e150, 1e300]))
    if kind == "diag":
        A = np.diag(rng.normal(size=n) * a_scale)
        B = np.diag(rng.uniform(0.5, 2, size=n) * data.draw(power_of_ten(-300, 150)))
    else:
        A = rng.normal(size=(n, n)) * a_scale
        with np.errstate(over="ignore"):
            A[rng.integers(0, n), rng.integers(0, n)] *= data.draw(power_of_ten(-150, 150))
        assume(np.all(np.isfinite(A)))
        m = n if kind == "full" else data.draw(st.integers(1, n - 1))
        B = rng.normal(size=(n, m)) * data.draw(power_of_ten(-150, 150))
    lam = data.draw(clustered_eigenvalues(n))
    V = data.draw(nearly_dependent(n))
    project = kind == "tall" and data.draw(st.booleans())
    result = outcome(lambda: assign(A, B, lam, V, project=project))
    if result is not None:
        check_assignment(result, A, B)


@settings(max_examples=25, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(2, 5))
def test_assign_jordan_chains_are_honest(data, n):
    """Jordan blocks (eig is unreliable there): residual and closed loop recomputed at 40 digits."""
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    A = np.diag(rng.normal(size=n) * data.draw(st.sampled_from([1.0, 1e8, 1e150])))
    B = np.diag(rng.uniform(0.5, 2, size=n) * data.draw(power_of_ten(-200, 50)))
    block = data.draw(st.integers(2, n))
    sizes = [block] + [1] * (n - block)
    lam = np.concatenate([np.full(block, -1.0), -2.0 - np.arange(n - block)]).astype(complex)
    lam = lam * data.draw(power_of_ten(-3, 3))
    V = data.draw(nearly_dependent(n))
    result = outcome(lambda: assign(A, B, lam, V, block_sizes=sizes))
    if result is not None:
        check_assignment(result, A, B)


# ---------------------------------------------------------------------------
# formation: the closed forms and custom eigenstructures


STRUCTURED = ["star", "cycle", "line", "tree"]


def random_parent(n: int, rng: np.random.Generator) -> np.ndarray:
    order = rng.permutation(n)
    parent = np.full(n, -1, dtype=np.int64)
    for k in range(1, n):
        parent[order[k]] = order[rng.integers(0, k)]
    return parent


@settings(max_examples=60, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(2, 6), topology=st.sampled_from(STRUCTURED))
def test_structured_formation_is_honest(data, n, topology):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    a, b = data.draw(diagonal_agents(n))
    f = data.draw(formations(n))
    kwargs: dict[str, Any] = {}
    if topology in ("star", "tree"):
        if data.draw(st.booleans()):
            kwargs["eigenvalues"] = data.draw(clustered_eigenvalues(n - 1))
    if topology == "tree":
        kwargs["parent"] = random_parent(n, rng)
    if topology in ("cycle", "line"):
        kwargs["margin"] = data.draw(power_of_ten(-6, 6))
    full = data.draw(st.booleans())
    agents = (np.diag(a), np.diag(b)) if full else (a, b)
    design = outcome(lambda: formation(*agents, f, topology=topology, **kwargs))
    if design is not None:
        check_design(design)


@settings(max_examples=30, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(2, 6), topology=st.sampled_from(STRUCTURED))
def test_structured_formation_scale_invariance(data, n, topology):
    """A formation is defined up to scale: ``2ᵏ f`` gives the same gain, for k in ±1000."""
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    a = rng.uniform(-2, 2, size=n)
    b = rng.uniform(0.5, 2, size=n) * rng.choice([-1, 1], size=n)
    f = data.draw(formations(n, zeros=False)) * 1.0
    f = f / np.abs(f).max()
    assume(np.abs(f).min() > 1e-6)
    kwargs: dict[str, Any] = {}
    if topology == "tree":
        kwargs["parent"] = random_parent(n, rng)
    reference = outcome(lambda: formation(a, b, f, topology=topology, **kwargs))
    assume(reference is not None)
    k = data.draw(st.integers(-1000, 1000))
    # the same formation only when 2ᵏ f is exact (an entry scaled into the subnormals, like
    # an imaginary part of 1e-106 times 2⁻⁹⁸⁸, is rounded: a different f, a different gain)
    assume(np.array_equal((f * 2.0**k) * 2.0**-k, f))
    scaled = outcome(lambda: formation(a, b, f * 2.0**k, topology=topology, **kwargs))
    assert scaled is not None, f"formation scaled by 2^{k} was refused"
    check_design(scaled)
    assert scaled.verification.converges == reference.verification.converges
    assert np.array_equal(dense(scaled.gain), dense(reference.gain))


@settings(max_examples=40, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(2, 6))
def test_custom_formation_is_honest(data, n):
    """Custom eigenstructures: nearly dependent V, clustered eigenvalues, Jordan blocks."""
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    f = data.draw(formations(n))
    V = data.draw(nearly_dependent(n))
    V[:, 0] = f
    others = data.draw(clustered_eigenvalues(n - 1))
    lam = np.concatenate([[0.0], others])
    sizes = None
    if data.draw(st.booleans()) and n >= 3:
        block = data.draw(st.integers(2, n - 1))
        lam[1 : 1 + block] = lam[1]
        sizes = [1, block] + [1] * (n - 1 - block)
    kind = data.draw(st.sampled_from(["diag", "full"]))
    a_scale = data.draw(st.sampled_from([1.0, 1e-150, 1e8, 1e17, 1e150]))
    if kind == "diag":
        a, b = data.draw(diagonal_agents(n))
        agents: tuple[Any, Any] = (a, b)
    else:
        A = rng.normal(size=(n, n)) * a_scale
        B = rng.normal(size=(n, n)) * data.draw(power_of_ten(-150, 150))
        agents = (A, B)
    design = outcome(
        lambda: formation(
            *agents, f, topology="custom", eigenvalues=lam, eigenvectors=V, block_sizes=sizes
        )
    )
    if design is not None:
        check_design(design)


@settings(max_examples=40, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(2, 6))
def test_rigid_formation_is_honest(data, n):
    a, b = data.draw(diagonal_agents(n))
    f = data.draw(formations(n))
    d = data.draw(power_of_ten(-100, 100))
    kwargs: dict[str, Any] = {}
    if n > 2 and data.draw(st.booleans()):
        kwargs["eigenvalues"] = data.draw(clustered_eigenvalues(n - 2))
    design = outcome(lambda: rigid_formation(a, b, f, d, **kwargs))
    if design is not None:
        check_design(design)


@settings(max_examples=40, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(2, 6), target=st.booleans())
def test_circular_motion_is_honest(data, n, target):
    a, b = data.draw(diagonal_agents(n))
    f = data.draw(formations(n))
    rate = data.draw(st.sampled_from([-1, 1])) * data.draw(power_of_ten(-8, 8))
    count = n - 1 if target else n - 2
    kwargs: dict[str, Any] = {}
    if count > 0 and data.draw(st.booleans()):
        kwargs["eigenvalues"] = data.draw(clustered_eigenvalues(count))
    design = outcome(lambda: circular_motion(a, b, f, rate, target=target, **kwargs))
    if design is not None:
        check_design(design)


# ---------------------------------------------------------------------------
# predict_edges (Theorem 2)


@settings(max_examples=40, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(2, 6))
def test_predict_edges_is_honest(data, n):
    """Edges clearly present in ``V J V⁻¹`` (40 digits) are predicted, clear zeros are not."""
    V = data.draw(nearly_dependent(n))
    if data.draw(st.booleans()):
        # structural zeros: a star eigenstructure (eq. (star eig)) scaled adversarially
        V = np.eye(n, dtype=np.complex128)
        V[:, 0] = data.draw(formations(n, zeros=False))
    lam = np.concatenate([[0.0], data.draw(clustered_eigenvalues(n - 1))])
    graph = outcome(lambda: predict_edges(lam, V))
    if graph is None:
        return
    with mpmath.workdps(DPS):
        # M = V Λ V⁻¹ does not depend on the columns' scale: normalise them (in mpmath,
        # independently of the designer) so that mpmath's LU sees a well-scaled matrix
        Vm = mp_matrix(V)
        for k in range(n):
            peak = max(abs(Vm[i, k]) for i in range(n))
            for i in range(n):
                Vm[i, k] /= peak
        M = Vm * mp_matrix(np.diag(lam)) * mpmath.inverse(Vm)
        cond = to_float(mpmath.mnorm(Vm, 1) * mpmath.mnorm(mpmath.inverse(Vm), 1))
        magnitude = np.array([[to_float(abs(M[i, j])) for j in range(n)] for i in range(n)])
    scale = max(1.0, float(magnitude.max()))
    thr = graph.tolerance * scale
    # what double precision cannot resolve: cond(V)·eps relative to the largest entry
    blur = 16 * n * cond * EPS * float(np.abs(lam).max()) * 2
    predicted = set(graph.edges)
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            if magnitude[i, j] > 2 * thr + blur:
                assert (j, i) in predicted, (i, j, magnitude[i, j], thr)
            if magnitude[i, j] < 0.5 * thr and blur < 0.5 * thr:
                assert (j, i) not in predicted, (i, j, magnitude[i, j], thr)


# ---------------------------------------------------------------------------
# sanity of the checks themselves: they do catch a false claim


def test_check_design_catches_a_false_convergence_claim():
    """A design whose closed loop was tampered with (an unstable mode) fails the check."""
    a = np.zeros(3)
    b = np.ones(3)
    design = formation(a, b, [1.0, 2.0, 3.0], topology="star")
    assert design.verification.converges
    check_design(design)
    bad_gain = dense(design.gain).copy()
    bad_gain[2, 2] = 0.5  # agent 2's eigenvalue becomes +0.5
    tampered = FormationDesign(
        **{
            **{k: getattr(design, k) for k in design.__dataclass_fields__},
            "gain": bad_gain,
            "closed_loop": np.diag(b) @ bad_gain,
            "graph": design.graph,
        }
    )
    with pytest.raises(AssertionError):
        check_design(tampered)


def test_check_error_rejects_a_silent_error():
    with pytest.raises(AssertionError):
        check_error(InvalidInputError("bad"))
    with pytest.raises(TypeError):
        check_error(
            IllConditionedError("the eigenvectors are singular here", condition=1.0, x=object())
        )


# ---------------------------------------------------------------------------
# every refusal added for badly scaled data, triggered and read


def test_assign_refuses_an_overflowing_target():
    A = np.array([[1.7e308, 1.7e308], [0.0, 1.0]])
    V = np.array([[0.99, 1.0], [0.99, -1.0]])
    with pytest.raises(InvalidInputError, match="V J − A V overflows double precision") as info:
        assign(A, np.eye(2), [-1.0, -2.0], V)
    assert "Rescale time" in info.value.message
    check_error(info.value)


def test_assign_refuses_a_gain_beyond_double_precision():
    V = np.array([[0.9, 0.1], [0.1, 0.9]])
    with pytest.raises(InvalidInputError, match="the gain overflows double precision") as info:
        assign(np.zeros((2, 2)), np.diag([1e-300, 1.0]), [-1e10, -1.0], V)
    assert "B is too small" in info.value.message and "1e-300" in info.value.message
    check_error(info.value)


def test_assign_refuses_an_overflowing_inverse():
    V = np.array([[1.0, 1.0], [1.0, 1.0 + 1e-9]])
    with pytest.raises(InvalidInputError, match=r"the gain F = W V⁻¹ overflows") as info:
        assign(np.zeros((2, 2)), 1e-300 * np.eye(2), [-1e5, -2e5], V)
    assert "cond(V)" in info.value.message
    check_error(info.value)


def test_assign_refuses_an_overflowing_closed_loop():
    V = np.array([[1.0, 1.0], [1.0, 1.0 + 1e-9]])
    with pytest.raises(InvalidInputError, match=r"A \+ B F .*overflows") as info:
        assign(np.zeros((2, 2)), 1e10 * np.eye(2), [-1e300, -2e300], V)
    check_error(info.value)


def test_full_agents_refuse_a_gain_beyond_double_precision():
    with pytest.raises(InvalidInputError, match=r"F = B⁻¹\(M − A\) overflows") as info:
        formation(np.zeros((3, 3)), 1e-300 * np.eye(3), [1.0, 2.0, 3.0], eigenvalues=[-1e10, -1e10])
    assert {1, 2} <= set(info.value.details["nodes"])
    check_error(info.value)


def test_left_eigenvector_of_a_subnormal_formation():
    from designer.topologies import star

    loop = star([1e-320, 2e-320, 3e-320])
    with pytest.raises(InvalidInputError, match=r"left eigenvector w \(entries 1/f\) overflows"):
        loop.left_eigenvector()
    design = formation(np.zeros(3), np.ones(3), [1e-320, 2e-320, 3e-320], topology="star")
    assert design.verification.converges  # the design itself is fine …
    assert design.verification.left_eigenvector is None  # … but w is not representable
    assert any("overflows double precision" in note for note in design.verification.notes)


def test_rounding_of_the_closed_loop_is_part_of_the_certificate():
    """|a₁| = 1e8 + 0.3 against λ = −1: A + B F is known to about 1e-8 only, so no claim."""
    a = np.array([0.5, 1e8 + 0.3, -0.3, 0.2])
    design = formation(a, np.ones(4), [1.0, 2.0, -1.0, 1j], topology="star")
    v = design.verification
    assert not v.converges
    assert any("is only known to ±" in note for note in v.notes), v.notes
    check_design(design)
    # and a drift the double-precision gain cannot cancel at all
    a[1] = 1e17
    v = formation(a, np.ones(4), [1.0, 2.0, -1.0, 1j], topology="star").verification
    assert not v.converges
    assert any("realises the designed closed loop only to" in note for note in v.notes)
    assert any("see the note on the realised closed loop" in note for note in v.notes)


def test_equilibrated_columns_accept_a_huge_formation_column():
    """V = [1e150·f, e₁, e₂]: cond(V) of the raw columns is 1e150, of the design 1."""
    f = 1e150 * np.array([1.0, 2.0, -1.0])
    V = np.eye(3, dtype=complex)
    V[:, 0] = f
    result = assign(np.zeros((3, 3)), np.eye(3), [0.0, -1.0, -2.0], V)
    assert result.condition < 100
    check_assignment(result, np.zeros((3, 3)), np.eye(3))
    design = formation(
        np.zeros(3), np.ones(3), f, topology="custom", eigenvalues=[0, -1, -2], eigenvectors=V
    )
    assert design.verification.converges
    check_design(design)
    assert predict_edges([0.0, -1.0, -2.0], V).edges == result.graph.edges


def test_a_tiny_input_gain_does_not_make_another_rows_gain_real():
    """Found by test_simulate_is_honest: b₁ = 5e-254 makes row 1 of F about 1e256, and the
    realness test compared Im F with that largest entry, so row 0's needed imaginary part
    (about 500) was dropped: the returned loop missed (A + B F) V = V Λ by 0.33 in column 1
    while the reported residual was 3e-254, and the modal trajectory was 20 % off."""
    a = np.array([-1.827439814661655, 1.5])
    b = np.array([-0.3680096238139797, 5.332797533613587e-254])
    f = np.array([1.0000000002e-61 + 9.68514496656e-312j, -1.15e-69 + 5.845287866872493e-71j])
    V = np.array(
        [
            [f[0], 1.0397760184478197 - 0.5717867494277682j],
            [f[1], -1.0224080165392606 + 0.14819739096088033j],
        ]
    )
    design = formation(a, b, f, topology="custom", eigenvalues=[0.0, -1100.0], eigenvectors=V)
    F = dense(design.gain)
    assert np.iscomplexobj(F) and not design.verification.is_real
    M = exact_closed_loop(np.diag(a), np.diag(b), F)
    with mpmath.workdps(DPS):
        for k, lam_k in enumerate([0.0, -1100.0]):
            v = mp_vector(V[:, k] / np.abs(V[:, k]).max())
            miss = ratio(mpmath.norm(M * v - lam_k * v), mp_fro(M) * mpmath.norm(v))
            assert miss <= 1e-12, (k, miss)
    check_design(design)
