"""Shared helpers of the convex design families (docs/theory.md §5, §6)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, connected_components

from .._checks import as_positive, as_tolerance, as_vector
from .._linalg import input_qr
from ..design import Agents
from ..errors import InfeasibleDesignError, InvalidInputError

#: objectives of :func:`choose_eigenvalues`
OBJECTIVES = ("margin", "gain", "sparsity")

#: constraints are tightened by this relative amount so that the returned
#: numbers meet the requested margin / decay rate despite the solver's tolerance
_BACKOFF = 1e-7
#: feasibility tests allowed to name the conflicting constraints
_FILTER_BUDGET = 60


# =============================================================================
# shared helpers
# =============================================================================


#: the shared parsers (optimize's own accepted only Python int/float, not np.float32)
_positive = as_positive
_tolerance = as_tolerance


def _choice(name: str, value: Any, options: Sequence[str]) -> str:
    if value not in options:
        raise InvalidInputError(
            f"unknown {name} {value!r}; use one of {', '.join(repr(o) for o in options)}.",
            **{name: str(value)},
        )
    return str(value)


def _dense(x: Any) -> np.ndarray:
    return np.asarray(x.toarray() if sp.issparse(x) else x)


def _input_inverse(B: np.ndarray) -> tuple[Any, Any]:
    """``(solve, miss)``: ``B⁺ X`` and the part of ``X`` outside ``Im B`` (one QR)."""
    n, m = B.shape
    if m == n and not np.any(B - np.diag(np.diag(B))):
        b = np.diag(B)
        if np.any(b == 0):
            raise InvalidInputError(
                "B is diagonal with zero entries: those agents have no input. "
                "Give every agent a nonzero input gain.",
                agents=np.flatnonzero(b == 0).tolist(),
            )

        def solve_diag(X: np.ndarray) -> np.ndarray:
            with np.errstate(over="ignore", invalid="ignore"):
                return _representable(X / (b[:, None] if X.ndim == 2 else b))

        def miss_diag(X: np.ndarray) -> np.ndarray:
            return np.zeros_like(X)

        return solve_diag, miss_diag
    qr = input_qr(B)  # the same rank test as designer.assign's
    if qr is None:
        raise InvalidInputError(
            "B has dependent columns (Ker B ≠ 0); remove redundant inputs so that B has "
            "full column rank."
        )
    Q, R, inv_perm = qr

    def solve_qr(X: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore", invalid="ignore"):
            W = np.asarray(sla.solve_triangular(R, Q.conj().T @ X))
            return _representable(W[inv_perm])

    def miss_qr(X: np.ndarray) -> np.ndarray:
        return np.asarray(X - Q @ (Q.conj().T @ X))

    return solve_qr, miss_qr


def _representable(X: np.ndarray) -> np.ndarray:
    """``X`` if every entry is finite; otherwise a clear error (a gain beyond double precision)."""
    if not np.all(np.isfinite(X)):
        raise InvalidInputError(
            "the gains this model needs exceed double precision (an input gain bᵢ tiny next to "
            "the formation's or A's entries): rescale the agents' inputs or the state units.",
        )
    return X


#: the largest entry the convex models accept in A, B and the gains: their data enter
#: quadratic forms (‖F‖², Gram matrices) that must not overflow, and the solver's
#: tolerances are relative to the data's scale
MODEL_DATA_LIMIT = 1e100


def _moderate(what: str, X: np.ndarray) -> None:
    """Refuse convex-model data whose entries exceed :data:`MODEL_DATA_LIMIT`."""
    peak = float(np.max(np.abs(X))) if X.size else 0.0
    if not peak <= MODEL_DATA_LIMIT:
        raise InvalidInputError(
            f"{what} has entries up to {peak:.3g}, beyond the {MODEL_DATA_LIMIT:g} the convex "
            "models accept (their quadratic forms would overflow): rescale the state or time "
            "units, or use the exact designs (formation, repair method='pseudoinverse').",
            limit=MODEL_DATA_LIMIT,
        )


def _unreached(n: int, mask: np.ndarray) -> list[int]:
    """Nodes that the best root cannot reach in the graph ``mask[target, source]`` (empty: fine)."""
    off = mask.copy()
    np.fill_diagonal(off, False)
    targets, sources = np.nonzero(off)
    adjacency = sp.csr_array(
        (np.ones(sources.size, dtype=np.int8), (sources, targets)), shape=(n, n)
    )
    ncomp, labels = connected_components(adjacency, directed=True, connection="strong")
    crossing = labels[sources] != labels[targets]
    has_in = np.zeros(ncomp, dtype=bool)
    has_in[labels[targets[crossing]]] = True
    best: np.ndarray | None = None
    for comp in np.flatnonzero(~has_in):
        start = int(np.flatnonzero(labels == comp)[0])
        reach = breadth_first_order(adjacency, start, directed=True, return_predecessors=False)
        if best is None or reach.size > best.size:
            best = reach
    assert best is not None
    missing = np.setdiff1d(np.arange(n), best)
    return [int(i) for i in missing]


def _disconnection_error(
    what: str, n: int, mask: np.ndarray, removed: Sequence[tuple[int, int]]
) -> InfeasibleDesignError | None:
    """An error naming the unreachable nodes (and the removed edges into them), or None."""
    missing = _unreached(n, mask)
    if not missing:
        return None
    into = [list(e) for e in removed if e[1] in set(missing)]
    return InfeasibleDesignError(
        f"{what} leaves node(s) {missing[:20]} unreachable from every root: no directed "
        "spanning tree exists, so 0 cannot be a simple eigenvalue (Problem 1 is infeasible). "
        "Allow at least one edge into those nodes from the rest of the graph.",
        status="infeasible",
        nodes=missing,
        zero_edges=into,
    )


def _formation(formation: Any, n: int) -> np.ndarray:
    if formation is None:
        raise InvalidInputError(
            "the formation vector f is needed (the eigenvector of the eigenvalue 0); pass "
            "formation=f."
        )
    f = as_vector("formation", formation, length=n).astype(np.complex128)
    if not np.any(f):
        raise InvalidInputError("f is the zero vector; give a nonzero formation configuration.")
    return f


def _is_real(*arrays: np.ndarray) -> bool:
    return not any(np.iscomplexobj(a) and np.any(np.asarray(a).imag) for a in arrays)


def _diagonal_if_possible(agents: Agents) -> Agents:
    """Agents given as diagonal matrices as ``a``, ``b`` vectors (the sparse models need them)."""
    if agents.is_diagonal:
        return agents
    A, B = np.asarray(agents.A), np.asarray(agents.B)
    if A.shape != B.shape or np.any(A - np.diag(np.diag(A))) or np.any(B - np.diag(np.diag(B))):
        return agents
    return Agents(a=np.diag(A).copy(), b=np.diag(B).copy())
