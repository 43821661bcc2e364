"""The agents' dynamics ``ẋ = A x + B u``: the :class:`Agents` type and its parser.

Every public function that takes agents parses them here, once, with
:func:`as_agents` (docs/theory.md §1, §7).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._checks import as_matrix, as_vector
from .errors import InvalidInputError

__all__ = ["Agents", "as_agents", "diagonal_arrays"]


@dataclass(frozen=True, eq=False)
class Agents:
    """The agents' dynamics ``ẋ = A x + B u``.

    Either diagonal (``a``, ``b`` 1-D: ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``, never expanded to
    dense matrices on structured paths) or full matrices ``A`` (n×n) and
    ``B`` (n×m).  Exactly one of the two forms is set.
    """

    a: np.ndarray | None = None
    b: np.ndarray | None = None
    A: np.ndarray | None = None
    B: np.ndarray | None = None

    @property
    def n(self) -> int:
        return int(self.a.size if self.a is not None else self.A.shape[0])  # type: ignore[union-attr]

    @property
    def is_diagonal(self) -> bool:
        return self.a is not None

    def dense(self) -> tuple[np.ndarray, np.ndarray]:
        """``(A, B)`` as dense matrices (O(n²) memory: small problems only)."""
        if self.a is not None and self.b is not None:
            return np.diag(self.a), np.diag(self.b)
        assert self.A is not None and self.B is not None
        return self.A, self.B


def _is_team(x: Any) -> bool:
    """Whether ``x`` is a :class:`designer.team.Team`, an ``AgentModel`` or a list of them.

    By class name: :mod:`designer.team` imports this module.
    """
    names = {"Team", "AgentModel"}
    if type(x).__name__ in names:
        return True
    return isinstance(x, list | tuple) and bool(x) and type(x[0]).__name__ in names


def as_agents(a_or_A: Any, b_or_B: Any = None) -> Agents:
    """Validate the agents' dynamics ``ẋ = A x + B u``.

    The public functions' ``agents`` argument is parsed here: an
    :class:`Agents`, a pair ``(a, b)`` or ``(A, B)``, or a mapping
    ``{"a": …, "b": …}`` / ``{"A": …, "B": …}`` — the forms the Python client
    and the JSON wire take too (docs/library.md, "One API").  The two arrays
    may also come as two arguments, ``as_agents(a, b)``.

    Parameters
    ----------
    a_or_A : Agents, pair, mapping, or (n,) / (n, n) array_like
        The agents (an :class:`Agents` is returned as is; a pair or a mapping
        is unpacked), or alone the first array: 1-D, the diagonal of ``A``
        (heterogeneous first-order agents ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``); 2-D, a full
        state matrix (arbitrary coupling, Section IV.A).
    b_or_B : (n,) or (n, m) array_like, optional
        With an array ``a_or_A``: 1-D, the input gains ``bᵢ`` (all nonzero);
        2-D, ``B`` with ``m ≤ n`` (``m < n`` for non-stabilizable agents,
        Theorem 4).

    Returns
    -------
    Agents
        Diagonal form (never expanded to matrices) or full form.

    Raises
    ------
    InvalidInputError
        Mixed 1-D/2-D input, wrong shapes, non-finite entries, some ``bᵢ = 0``
        (named in ``details["nodes"]``), a pair or mapping of another shape.
    """
    if isinstance(a_or_A, Agents):
        if b_or_B is not None:
            raise InvalidInputError("pass either an Agents object or a and b, not both.")
        return a_or_A
    if b_or_B is None:
        if isinstance(a_or_A, tuple | list) and len(a_or_A) == 2 and _is_pair(a_or_A):
            return as_agents(*a_or_A)
        if isinstance(a_or_A, Mapping):
            return _from_mapping(a_or_A)
        if _is_team(a_or_A):
            raise InvalidInputError(
                "these agents are a team (agents with their own dynamics, docs/theory.md §12): "
                "design it with designer.team_formation (or team_rigid_formation, "
                "team_circular_motion, affine_team_formation); this function takes first-order "
                "agents, a pair (a, b) or (A, B)."
            )
        raise InvalidInputError(
            "b (or B) is missing: give the agents as a pair (a, b) of 1-D arrays, a pair "
            "(A, B) of matrices, a mapping with those keys or an Agents."
        )
    a_dim = a_or_A.ndim if type(a_or_A) is np.ndarray else np.ndim(a_or_A)
    b_dim = b_or_B.ndim if type(b_or_B) is np.ndarray else np.ndim(b_or_B)
    if a_dim == 1 and b_dim == 1:
        a = as_vector("a", a_or_A)
        b = as_vector("b", b_or_B, length=a.size)
        if not b.all():  # some bᵢ = 0
            zero = np.flatnonzero(b == 0)
            raise InvalidInputError(
                f"b is zero at agent(s) {zero[:20].tolist()}: those agents have no input. "
                "Give every agent a nonzero b, or pass full matrices A, B with only the "
                "actuated columns (Theorem 4: designer.check_conditions).",
                nodes=zero.tolist(),
            )
        return Agents(a=a, b=b)
    if a_dim == 2 and b_dim == 2:
        A = as_matrix("A", a_or_A)
        n = A.shape[0]
        if A.shape[1] != n:
            raise InvalidInputError(f"A must be square (n×n), got shape {A.shape}.")
        B = as_matrix("B", b_or_B, rows=n)
        if B.shape[1] > n:
            raise InvalidInputError(
                f"B must be n×m with m ≤ n (n = {n}), got shape {B.shape}; "
                "more inputs than states leaves Ker B ≠ 0."
            )
        return Agents(A=A, B=B)
    raise InvalidInputError(
        f"give either 1-D a and b (diagonal agents) or 2-D A and B (full matrices); "
        f"got a {a_dim}-D a and a {b_dim}-D b."
    )


def _is_pair(given: tuple[Any, ...] | list[Any]) -> bool:
    """A pair of arrays ``(a, b)``, not the two numbers of a 1-D ``a`` of two agents."""
    return not isinstance(given[0], _NUMBERS) and not isinstance(given[1], _NUMBERS)


#: scalars: a list of them is one vector, never a pair of arrays
_NUMBERS = (int, float, complex, np.number, np.bool_)


def _from_mapping(agents: Mapping[str, Any]) -> Agents:
    """``{"a", "b"}`` or ``{"A", "B"}`` (a ``"kind"`` key, as on the wire, is allowed)."""
    keys = set(agents) - {"kind"}
    if keys in ({"a", "b"}, {"A", "B"}):
        first, second = ("a", "b") if "a" in keys else ("A", "B")
        return as_agents(agents[first], agents[second])
    raise InvalidInputError(
        f"agents: give {{'a': ..., 'b': ...}} (diagonal) or {{'A': ..., 'B': ...}} (matrices), "
        f"got keys {sorted(map(str, agents))}."
    )


def diagonal_arrays(agents: Any) -> tuple[Any, Any]:
    """``(a, b)`` of diagonal agents, either ``None`` where not given (the caller's default).

    ``agents`` is ``None``, a pair ``(a, b)`` (an entry may be ``None``), a
    mapping ``{"a": …, "b": …}`` or a diagonal :class:`Agents`; the arrays are
    returned unchecked, for the caller's own checks (the affine designs, whose
    agents default to ``a = 0``, ``b = 1``).
    """
    if agents is None:
        return None, None
    if isinstance(agents, Agents):
        if not agents.is_diagonal:
            raise InvalidInputError(
                "these agents must be diagonal (ẋᵢ = aᵢ xᵢ + bᵢ uᵢ): give 1-D a and b."
            )
        return agents.a, agents.b
    if isinstance(agents, Mapping) and set(agents) - {"kind"} <= {"a", "b"}:
        return agents.get("a"), agents.get("b")
    if isinstance(agents, tuple | list) and len(agents) == 2:
        return agents[0], agents[1]
    raise InvalidInputError(
        "agents: give a pair (a, b) of 1-D arrays, a mapping {'a': ..., 'b': ...} or a diagonal "
        f"Agents, got {type(agents).__name__}."
    )
