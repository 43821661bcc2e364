"""Agents with their own dynamics: agent models and teams (docs/theory.md §12).

Each agent ``i`` of a team is a small LTI system with a planar position output,

    ẋᵢ = Aᵢ xᵢ + Bᵢ uᵢ,   yᵢ = Cᵢ xᵢ ∈ C,

``xᵢ ∈ C^{nᵢ}``, ``uᵢ ∈ C^{mᵢ}``, ``Cᵢ`` a row.  Complex numbers are points of the
plane, so a real model acts on the ``x`` and ``y`` axes alike (one model per axis
is the same model).  The paper's agents are ``nᵢ = mᵢ = 1``, ``Cᵢ = 1``
(:func:`first_order`); a double integrator is ``Aᵢ = [[0, 1], [0, −d]]``,
``Bᵢ = [[0], [1]]``, ``Cᵢ = [1, 0]`` (:func:`double_integrator`).

An :class:`AgentModel` is validated once when it is made: shapes, finite
entries, independent inputs, a **rest state** ``(ξ, ω)`` with ``A ξ + B ω = 0``,
``C ξ = 1`` (the agent can hold a position; minimum-norm solution), and
**stabilizability** (every uncontrollable mode has ``Re < 0``, PBH).  A
:class:`Team` is a tuple of distinct models plus, per agent, which model it
is: a homogeneous team of 10⁶ double integrators stores one model and no
per-agent copy of it.  When a model fails its checks inside a team, the error
names the agents that use it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import scipy.sparse as sp

from ._checks import as_matrix, as_tolerance, as_vector
from .assign import uncontrollable_modes
from .errors import InvalidInputError

__all__ = [
    "AgentModel",
    "Team",
    "agent_model",
    "first_order",
    "double_integrator",
    "integrator_chain",
    "as_team",
]

#: relative residual up to which ``A ξ + B ω = 0``, ``C ξ = 1`` counts as solved
REST_TOL = 1e-10

#: the largest agent order accepted (the per-agent work is O(nᵢ³))
MAX_ORDER = 64


@dataclass(frozen=True, eq=False)
class AgentModel:
    """One agent's dynamics ``ẋ = A x + B u``, ``y = C x``, validated.

    Attributes
    ----------
    name : str
        What kind of agent this is (``"first_order"``, ``"double_integrator"``,
        a user's name such as ``"drone"``).
    A : ndarray, shape (n, n)
    B : ndarray, shape (n, m)
        Independent columns (``Ker B = 0``).
    C : ndarray, shape (n,)
        The position output row: ``y = C x``.
    rest_state : ndarray, shape (n,)
        ``ξ``: the state at rest at position 1 (``A ξ + B ω = 0``, ``C ξ = 1``).
    rest_input : ndarray, shape (m,)
        ``ω``: the input that holds it there.
    labels : tuple of str
        A name per state component (``("position", "velocity")``).
    uncontrollable : tuple of complex
        Eigenvalues of ``A`` that no input moves (all with ``Re < 0``: they stay
        in every closed loop).
    """

    name: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    rest_state: np.ndarray
    rest_input: np.ndarray
    labels: tuple[str, ...]
    uncontrollable: tuple[complex, ...] = ()

    @property
    def order(self) -> int:
        """``n``: the number of state components."""
        return int(self.A.shape[0])

    @property
    def inputs(self) -> int:
        """``m``: the number of inputs."""
        return int(self.B.shape[1])

    @property
    def is_real(self) -> bool:
        return not (np.iscomplexobj(self.A) or np.iscomplexobj(self.B) or np.iscomplexobj(self.C))

    @property
    def is_first_order(self) -> bool:
        """The paper's agent: one state, one input, the state is the position."""
        return self.order == 1 and self.inputs == 1 and complex(self.C[0]) == 1

    def describe(self) -> dict[str, Any]:
        """A JSON-friendly summary (complex entries as ``[re, im]`` pairs only when complex)."""
        return {
            "name": self.name,
            "order": self.order,
            "inputs": self.inputs,
            "labels": list(self.labels),
            "A": _plain(self.A),
            "B": _plain(self.B),
            "C": _plain(self.C),
            "rest_state": _plain(self.rest_state),
            "rest_input": _plain(self.rest_input),
        }


def _plain(x: np.ndarray) -> Any:
    if np.iscomplexobj(x) and np.any(x.imag):
        return np.stack([x.real, x.imag], axis=-1).tolist()
    return np.real(x).tolist()


class _ModelProblem(InvalidInputError):
    """A model that fails a check; :class:`Team` re-raises it naming the agents."""


def _rest_state(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-norm ``(ξ, ω)`` with ``A ξ + B ω = 0``, ``C ξ = 1`` (docs/theory.md §12).

    ``n + 1`` equations in ``n + m`` unknowns: one solve when square (the
    paper's agents, every single-input agent), else the SVD's minimum-norm
    least-squares solution; refused when it does not solve the system.
    """
    n, m = B.shape
    S = np.zeros((n + 1, n + m), dtype=np.result_type(A, B, C, float))
    S[:n, :n] = A
    S[:n, n:] = B
    S[n, :n] = C
    rhs = np.zeros(n + 1, dtype=S.dtype)
    rhs[n] = 1.0
    z: np.ndarray | None = None
    if m == 1:
        try:
            z = np.linalg.solve(S, rhs)
        except np.linalg.LinAlgError:
            z = None
    if z is None:
        z = np.linalg.lstsq(S, rhs, rcond=None)[0]
    scale = max(1.0, float(np.abs(S).max()))
    miss = float(np.abs(S @ z - rhs).max())
    if not np.all(np.isfinite(z)) or miss > REST_TOL * scale * max(1.0, float(np.abs(z).max())):
        raise _ModelProblem(
            "cannot hold a position: no rest state ξ, ω with A ξ + B ω = 0 and C ξ = 1 "
            f"(the best least-squares attempt misses by {miss:.2e}); an agent whose position "
            "output cannot stay constant at a nonzero value cannot keep a formation — check C "
            "(the position row) and that some input can balance the drift at rest"
        )
    return z[:n], z[n:]


def agent_model(
    A: Any,
    B: Any,
    C: Any,
    *,
    name: str = "custom",
    labels: Sequence[str] | None = None,
    tol: float = 1e-10,
) -> AgentModel:
    """Validate an agent model ``ẋ = A x + B u``, ``y = C x`` (docs/theory.md §12).

    Parameters
    ----------
    A : (n, n) array_like
    B : (n,) or (n, m) array_like
        Input matrix with independent columns (a 1-D ``B`` is one input).
    C : (n,) or (1, n) array_like
        The position output row.
    name : str
        What the agent is (reported in tables and errors).
    labels : sequence of str, optional
        A name per state component; default ``position`` when ``C = e₀`` and
        ``velocity``, ``acceleration`` along an integrator chain (``A[k] = e_{k+1}``),
        and ``x[k]`` otherwise.
    tol : float
        Rank tolerance of the stabilizability (PBH) test.

    Returns
    -------
    AgentModel

    Raises
    ------
    InvalidInputError
        Wrong shapes or non-finite entries; dependent input columns; no rest
        state (the agent cannot hold a position); an uncontrollable mode with
        ``Re ≥ 0`` (not stabilizable).

    Examples
    --------
    >>> from designer.team import agent_model
    >>> m = agent_model([[0, 1], [0, -0.5]], [[0], [1]], [1, 0], name="damped")
    >>> m.rest_state.tolist(), m.rest_input.tolist()
    ([1.0, 0.0], [0.0])
    """
    if not isinstance(name, str) or not name:
        raise InvalidInputError(f"name must be a non-empty string, got {name!r}.")
    tol = as_tolerance(tol)
    A_ = as_matrix("A", A)
    n = A_.shape[0]
    if A_.shape[1] != n:
        raise _ModelProblem(f"has A of shape {A_.shape}; A must be square (n×n)")
    if n > MAX_ORDER:
        raise _ModelProblem(f"has order {n}; at most {MAX_ORDER} states per agent are accepted")
    B_raw = np.asarray(B)
    if B_raw.ndim == 1:
        B_raw = B_raw.reshape(-1, 1)
    if B_raw.ndim != 2 or B_raw.shape[0] != n:
        raise _ModelProblem(f"has B of shape {np.shape(B)}; with A {n}×{n}, B must be {n}×m")
    B_ = as_matrix("B", B_raw, rows=n)
    m = B_.shape[1]
    if m == 0 or m > n:
        raise _ModelProblem(f"has {m} inputs for {n} states; give 1 ≤ m ≤ n input columns")
    if np.linalg.matrix_rank(B_) < m:
        raise _ModelProblem("has dependent input columns (Ker B ≠ 0); drop the redundant inputs")
    C_raw = np.asarray(C)
    if C_raw.ndim == 2 and C_raw.shape[0] == 1:
        C_raw = C_raw[0]
    if C_raw.ndim != 1 or C_raw.size != n:
        raise _ModelProblem(f"has C of shape {np.shape(C)}; C must be the position row, 1×{n}")
    C_ = as_vector("C", C_raw, length=n)
    if not np.any(C_):
        raise _ModelProblem("has C = 0: it has no position output")
    xi, omega = _rest_state(A_, B_, C_)
    modes = uncontrollable_modes(A_, B_, tol)
    bad = [mu for mu in modes if not mu.real < 0]
    if bad:
        shown = [complex(round(b.real, 12), round(b.imag, 12)) for b in bad]
        raise _ModelProblem(
            f"is not stabilizable: the mode(s) {shown} "
            "of A have Re ≥ 0 and no input moves them (PBH rank test); such an agent drifts "
            "whatever its neighbours do — give it an input that reaches those modes"
        )
    if labels is None:
        e0 = np.zeros(n)
        e0[0] = 1.0
        if np.array_equal(C_, e0):
            # ṗ = v, v̇ = a, …: name the derivatives along an integrator chain
            derivatives = ("position", "velocity", "acceleration", "jerk")
            names = ["position"] + [f"x[{k}]" for k in range(1, n)]
            for k in range(min(n - 1, len(derivatives) - 1)):
                row = np.zeros(n)
                row[k + 1] = 1.0
                if not np.array_equal(A_[k], row):
                    break
                names[k + 1] = derivatives[k + 1]
        else:
            names = [f"x[{k}]" for k in range(n)]
    else:
        names = [str(s) for s in labels]
        if len(names) != n:
            raise InvalidInputError(f"labels must name each of the {n} states, got {len(names)}.")
    real = not (np.iscomplexobj(A_) or np.iscomplexobj(B_) or np.iscomplexobj(C_))
    if real:
        xi, omega = np.real(xi), np.real(omega)
    return AgentModel(
        name=name,
        A=A_,
        B=B_,
        C=C_,
        rest_state=xi,
        rest_input=omega,
        labels=tuple(names),
        uncontrollable=tuple(complex(mu) for mu in modes),
    )


def _checked(build: Any, *args: Any, **kwargs: Any) -> AgentModel:
    try:
        return build(*args, **kwargs)  # type: ignore[no-any-return]
    except _ModelProblem as err:
        raise InvalidInputError(f"this agent model {err.message}.") from None


def first_order(a: float = 0.0, b: float = 1.0) -> AgentModel:
    """The paper's agent ``ẋ = a x + b u``, ``y = x`` (needs ``b ≠ 0``).

    Parameters
    ----------
    a : float or complex
        The agent's own dynamics (``a < 0``: it drifts back to 0 alone).
    b : float or complex
        Its input gain, nonzero.

    Rest state ``ξ = 1``, ``ω = −a/b``.
    """
    if complex(b) == 0:
        raise InvalidInputError("b = 0: a first-order agent needs an input (b ≠ 0).")
    return _checked(agent_model, [[a]], [[b]], [1.0], name="first_order", labels=("position",))


def double_integrator(damping: float = 0.0, gain: float = 1.0) -> AgentModel:
    """Position and velocity: ``ṗ = v``, ``v̇ = −d v + g u``, ``y = p``.

    Parameters
    ----------
    damping : float
        ``d ≥ 0`` (linear drag).
    gain : float
        Input gain ``g ≠ 0`` (1/mass).

    Rest state ``ξ = (1, 0)``, ``ω = 0``.
    """
    d = float(damping)
    g = float(gain)
    if not (np.isfinite(d) and d >= 0):
        raise InvalidInputError(f"damping must be a finite number ≥ 0, got {damping!r}.")
    if not (np.isfinite(g) and g != 0):
        raise InvalidInputError(f"gain must be a finite nonzero number, got {gain!r}.")
    return _checked(
        agent_model,
        [[0.0, 1.0], [0.0, -d]],
        [[0.0], [g]],
        [1.0, 0.0],
        name="double_integrator",
        labels=("position", "velocity"),
    )


def integrator_chain(order: int, damping: float = 0.0) -> AgentModel:
    """``order`` integrators in series (position, velocity, acceleration, …), the last damped.

    Parameters
    ----------
    order : int
        How many integrators, 1 to 8 (the state's size; the output is the first).
    damping : float
        Linear drag on the last state: its equation is ``ẋₖ = −damping·xₖ + u``.

    ``order = 1`` is :func:`first_order` with ``a = 0`` and ``order = 2`` the
    :func:`double_integrator`; ``order = 3`` a jerk-controlled agent.
    """
    if isinstance(order, bool) or not isinstance(order, int | np.integer) or not 1 <= order <= 8:
        raise InvalidInputError(f"order must be an integer in 1..8, got {order!r}.")
    k = int(order)
    A = np.diag(np.ones(k - 1), 1)
    A[k - 1, k - 1] = -float(damping)
    B = np.zeros((k, 1))
    B[k - 1, 0] = 1.0
    C = np.zeros(k)
    C[0] = 1.0
    names = ("position", "velocity", "acceleration", "jerk") + tuple(f"x[{j}]" for j in range(4, k))
    name = {1: "first_order", 2: "double_integrator", 3: "triple_integrator"}.get(
        k, f"integrator_chain_{k}"
    )
    return _checked(agent_model, A, B, C, name=name, labels=names[:k])


# ---------------------------------------------------------------------------
# teams


@dataclass(frozen=True, eq=False)
class Team:
    """``N`` agents, each one of a few distinct :class:`AgentModel` s.

    Attributes
    ----------
    models : tuple of AgentModel
        The distinct models (by identity).
    kinds : ndarray of int64, shape (N,), or None
        ``kinds[i]`` indexes ``models`` for agent ``i``; None for a homogeneous
        team (every agent is ``models[0]``, nothing stored per agent).
    size : int
        ``N``.

    The stacked state is ``x = (x₀, x₁, …)``: agent ``i`` owns
    ``x[state_offsets[i] : state_offsets[i + 1]]`` and the inputs
    ``u[input_offsets[i] : input_offsets[i + 1]]``.
    """

    models: tuple[AgentModel, ...]
    kinds: np.ndarray | None
    size: int

    # -- constructors --------------------------------------------------------

    @classmethod
    def homogeneous(cls, model: AgentModel, size: int) -> Team:
        """``size`` copies of one model (stored once)."""
        if not isinstance(model, AgentModel):
            raise InvalidInputError(
                f"model must be a designer.team.AgentModel, got {type(model).__name__}."
            )
        if isinstance(size, bool) or not isinstance(size, int | np.integer) or size < 1:
            raise InvalidInputError(f"size must be a positive integer, got {size!r}.")
        return cls(models=(model,), kinds=None, size=int(size))

    @classmethod
    def of(cls, models: Sequence[AgentModel]) -> Team:
        """One model per agent (the same object may repeat; distinct objects are kept apart)."""
        items = list(models)
        if not items:
            raise InvalidInputError("a team needs at least one agent.")
        index: dict[int, int] = {}
        distinct: list[AgentModel] = []
        kinds = np.empty(len(items), dtype=np.int64)
        for i, model in enumerate(items):
            if not isinstance(model, AgentModel):
                raise InvalidInputError(
                    f"agent {i} is a {type(model).__name__}, not an AgentModel; build it with "
                    "designer.team.first_order, double_integrator or agent_model.",
                    nodes=[i],
                )
            k = index.setdefault(id(model), len(distinct))
            if k == len(distinct):
                distinct.append(model)
            kinds[i] = k
        if len(distinct) == 1:
            return cls(models=(distinct[0],), kinds=None, size=len(items))
        return cls(models=tuple(distinct), kinds=kinds, size=len(items))

    @classmethod
    def from_kinds(cls, models: Sequence[AgentModel], kinds: Any) -> Team:
        """Distinct ``models`` and ``kinds[i]``, the model of agent ``i`` (vectorised)."""
        ms = tuple(models)
        if not ms or not all(isinstance(m, AgentModel) for m in ms):
            raise InvalidInputError("models must be a non-empty sequence of AgentModel.")
        k = np.asarray(kinds)
        if k.ndim != 1 or k.size == 0 or not np.issubdtype(k.dtype, np.integer):
            raise InvalidInputError("kinds must be a non-empty 1-D array of model indices.")
        bad = np.flatnonzero((k < 0) | (k >= len(ms)))
        if bad.size:
            raise InvalidInputError(
                f"agent(s) {bad[:20].tolist()} have model indices outside 0..{len(ms) - 1}.",
                nodes=bad.tolist(),
            )
        if len(ms) == 1:
            return cls(models=ms, kinds=None, size=int(k.size))
        return cls(models=ms, kinds=k.astype(np.int64), size=int(k.size))

    @classmethod
    def first_order(cls, a: Any, b: Any) -> Team:
        """The paper's agents ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``: one model per distinct ``(aᵢ, bᵢ)``."""
        a_ = as_vector("a", a)
        b_ = as_vector("b", b, length=a_.size)
        zero = np.flatnonzero(b_ == 0)
        if zero.size:
            raise InvalidInputError(
                f"b is zero at agent(s) {zero[:20].tolist()}: those agents have no input.",
                nodes=zero.tolist(),
            )
        pairs = np.stack([a_.astype(complex), b_.astype(complex)], axis=1)
        uniq, kinds = np.unique(pairs, axis=0, return_inverse=True)
        real = not (np.iscomplexobj(a_) or np.iscomplexobj(b_))
        models = []
        for ai, bi in uniq:
            models.append(first_order(ai.real if real else ai, bi.real if real else bi))
        return cls.from_kinds(models, kinds.reshape(-1))

    @classmethod
    def from_matrices(
        cls,
        A: Sequence[Any],
        B: Sequence[Any],
        C: Sequence[Any],
        names: Sequence[str] | None = None,
    ) -> Team:
        """Arbitrary per-agent ``(Aᵢ, Bᵢ, Cᵢ)``; a failing agent is named in the error."""
        if not (len(A) == len(B) == len(C)) or len(A) == 0:
            raise InvalidInputError(
                f"give one A, B and C per agent: got {len(A)}, {len(B)} and {len(C)}."
            )
        if names is not None and len(names) != len(A):
            raise InvalidInputError(f"names must name each of the {len(A)} agents.")
        models = []
        for i in range(len(A)):
            name = "custom" if names is None else str(names[i])
            try:
                models.append(agent_model(A[i], B[i], C[i], name=name))
            except _ModelProblem as err:
                raise InvalidInputError(f"agent {i} ({name}) {err.message}.", nodes=[i]) from None
            except InvalidInputError as err:
                raise InvalidInputError(f"agent {i} ({name}): {err.message}", nodes=[i]) from None
        return cls.of(models)

    # -- sizes and layout ----------------------------------------------------

    @property
    def is_homogeneous(self) -> bool:
        return self.kinds is None

    @cached_property
    def kind_array(self) -> np.ndarray:
        """``kinds`` as an array also for a homogeneous team (zeros; O(N) on first use)."""
        if self.kinds is None:
            return np.zeros(self.size, dtype=np.int64)
        return self.kinds

    @cached_property
    def orders(self) -> np.ndarray:
        """``nᵢ`` per agent."""
        per_model = np.array([m.order for m in self.models], dtype=np.int64)
        return per_model[self.kind_array]

    @cached_property
    def input_counts(self) -> np.ndarray:
        """``mᵢ`` per agent."""
        per_model = np.array([m.inputs for m in self.models], dtype=np.int64)
        return per_model[self.kind_array]

    @cached_property
    def state_offsets(self) -> np.ndarray:
        """``N + 1`` offsets of the agents' states in the stacked state."""
        return _offsets(self.orders)

    @cached_property
    def input_offsets(self) -> np.ndarray:
        """``N + 1`` offsets of the agents' inputs in the stacked input."""
        return _offsets(self.input_counts)

    @property
    def states(self) -> int:
        """``Σ nᵢ``."""
        return int(self.state_offsets[-1])

    @property
    def inputs(self) -> int:
        """``Σ mᵢ``."""
        return int(self.input_offsets[-1])

    @cached_property
    def state_agent(self) -> np.ndarray:
        """The agent owning each stacked state component."""
        return np.repeat(np.arange(self.size, dtype=np.int64), self.orders)

    @cached_property
    def input_agent(self) -> np.ndarray:
        """The agent owning each stacked input component."""
        return np.repeat(np.arange(self.size, dtype=np.int64), self.input_counts)

    def model_of(self, agent: int) -> AgentModel:
        return self.models[int(self.kind_array[agent])]

    def members(self, kind: int) -> np.ndarray:
        """The agents whose model is ``models[kind]``."""
        if self.kinds is None:
            return np.arange(self.size, dtype=np.int64)
        return np.flatnonzero(self.kinds == kind)

    @property
    def is_first_order(self) -> bool:
        """Every agent is the paper's first-order agent."""
        return all(m.is_first_order for m in self.models)

    @property
    def is_real(self) -> bool:
        return all(m.is_real for m in self.models)

    # -- stacked matrices ----------------------------------------------------

    def block_diagonal(self, blocks: Sequence[np.ndarray], *, rows: str, cols: str) -> sp.csr_array:
        """``blkdiag`` of one block per model (``blocks[k]`` for agents of kind ``k``).

        ``rows``/``cols`` name the layout of the block's rows and columns:
        ``"state"``, ``"input"`` or ``"output"`` (one per agent).  Vectorised:
        O(N · nnz(block)), no per-agent Python.
        """
        r_off = self._layout(rows)
        c_off = self._layout(cols)
        shape = (int(r_off[-1]), int(c_off[-1]))
        parts_r, parts_c, parts_v = [], [], []
        for k, block in enumerate(blocks):
            b = np.atleast_2d(np.asarray(block))
            br, bc = np.nonzero(b)
            if br.size == 0:
                continue
            agents = self.members(k)
            parts_r.append((r_off[agents][:, None] + br[None, :]).ravel())
            parts_c.append((c_off[agents][:, None] + bc[None, :]).ravel())
            parts_v.append(np.broadcast_to(b[br, bc], (agents.size, br.size)).ravel())
        dtype = np.result_type(*[np.asarray(b).dtype for b in blocks], float)
        if not parts_r:
            return sp.csr_array(shape, dtype=dtype)
        coo = sp.coo_array(
            (
                np.concatenate(parts_v).astype(dtype),
                (np.concatenate(parts_r), np.concatenate(parts_c)),
            ),
            shape=shape,
        )
        return sp.csr_array(coo)

    def _layout(self, name: str) -> np.ndarray:
        if name == "state":
            return self.state_offsets
        if name == "input":
            return self.input_offsets
        if name == "output":
            return np.arange(self.size + 1, dtype=np.int64)
        raise InvalidInputError(f"layout must be 'state', 'input' or 'output', got {name!r}.")

    @cached_property
    def A(self) -> sp.csr_array:
        """Stacked ``blkdiag(Aᵢ)`` (sparse)."""
        return self.block_diagonal([m.A for m in self.models], rows="state", cols="state")

    @cached_property
    def B(self) -> sp.csr_array:
        """Stacked ``blkdiag(Bᵢ)`` (sparse)."""
        return self.block_diagonal([m.B for m in self.models], rows="state", cols="input")

    @cached_property
    def C(self) -> sp.csr_array:
        """Stacked ``blkdiag(Cᵢ)``, ``N × Σnᵢ``: positions ``y = C x``."""
        return self.block_diagonal([m.C[None, :] for m in self.models], rows="output", cols="state")

    def stacked(self, per_model: Sequence[np.ndarray]) -> np.ndarray:
        """Concatenate one vector per agent, given one vector per model (vectorised)."""
        first = [np.asarray(v) for v in per_model]
        dtype = np.result_type(*[v.dtype for v in first], float)
        out = np.zeros(self.states, dtype=dtype)
        for k, v in enumerate(first):
            agents = self.members(k)
            idx = self.state_offsets[agents][:, None] + np.arange(v.size)[None, :]
            out[idx.ravel()] = np.broadcast_to(v, (agents.size, v.size)).ravel()
        return out

    @cached_property
    def rest_states(self) -> np.ndarray:
        """``(ξᵢ)ᵢ`` stacked: the team at rest with every position 1."""
        return self.stacked([m.rest_state for m in self.models])

    def at_rest(self, positions: Any) -> np.ndarray:
        """The stacked state ``(yᵢ ξᵢ)ᵢ``: every agent at rest at ``positions[i]``."""
        y = as_vector("positions", positions, length=self.size).astype(np.complex128)
        return self.rest_states * np.repeat(y, self.orders)

    def positions(self, states: Any) -> np.ndarray:
        """``y = C x`` for one stacked state (n,) or many (T, n)."""
        X = np.asarray(states)
        if X.shape[-1] != self.states:
            raise InvalidInputError(
                f"states must have {self.states} components per sample, got shape {X.shape}."
            )
        return np.asarray((self.C @ X.T).T)

    def component(self, states: Any, label: str) -> np.ndarray:
        """The component named ``label`` (e.g. ``"velocity"``) of every agent that has one.

        Returns ``(…, N)`` with NaN for agents without that component.
        """
        X = np.asarray(states)
        idx = np.full(self.size, -1, dtype=np.int64)
        for k, m in enumerate(self.models):
            if label in m.labels:
                agents = self.members(k)
                idx[agents] = self.state_offsets[agents] + m.labels.index(label)
        if not np.any(idx >= 0):
            raise InvalidInputError(f"no agent of this team has a state named {label!r}.")
        out = np.full(X.shape[:-1] + (self.size,), np.nan, dtype=np.complex128)
        have = idx >= 0
        out[..., have] = X[..., idx[have]]
        return out

    def describe(self) -> dict[str, Any]:
        """Models and how many agents use each (JSON-friendly)."""
        counts = np.bincount(self.kind_array, minlength=len(self.models))
        return {
            "agents": self.size,
            "states": self.states,
            "inputs": self.inputs,
            "models": [
                {**m.describe(), "agents": int(c)} for m, c in zip(self.models, counts, strict=True)
            ],
        }


def _offsets(sizes: np.ndarray) -> np.ndarray:
    out = np.zeros(sizes.size + 1, dtype=np.int64)
    np.cumsum(sizes, out=out[1:])
    return out


def as_team(team: Any, size: int | None = None) -> Team:
    """A :class:`Team` from a team, one model (with ``size``) or a list of models.

    Parameters
    ----------
    team : Team, AgentModel or sequence of AgentModel
        A team (returned as it is), one model for every agent, or one model per agent.
    size : int, optional
        How many agents: required with one model, checked against a team or a list.
    """
    if isinstance(team, Team):
        if size is not None and size != team.size:
            raise InvalidInputError(f"size={size} does not match the team's {team.size} agents.")
        return team
    if isinstance(team, AgentModel):
        if size is None:
            raise InvalidInputError("one agent model needs size= (how many agents).")
        return Team.homogeneous(team, size)
    if isinstance(team, list | tuple):
        built = Team.of(team)
        if size is not None and size != built.size:
            raise InvalidInputError(f"size={size} does not match the {built.size} models given.")
        return built
    raise InvalidInputError(
        f"a team must be a designer.team.Team, an AgentModel with size=, or a list of "
        f"AgentModel; got {type(team).__name__}."
    )
