"""The agents' dynamics ``ẋ = A x + B u``: the :class:`Agents` type and its parser.

Every public function that takes agents parses them here, once, with
:func:`as_agents` (docs/theory.md §1, §7).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ._checks import as_matrix, as_vector
from .errors import InvalidInputError

__all__ = ["Agents", "as_agents"]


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


def as_agents(a_or_A: Any, b_or_B: Any = None) -> Agents:
    """Validate the agents' dynamics ``ẋ = A x + B u``.

    Parameters
    ----------
    a_or_A : (n,) or (n, n) array_like, or Agents
        1-D: the diagonal of ``A`` (heterogeneous first-order agents
        ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``); 2-D: a full state matrix (arbitrary coupling,
        Section IV.A).  An :class:`Agents` is returned as is.
    b_or_B : (n,) or (n, m) array_like
        1-D: the input gains ``bᵢ`` (all nonzero); 2-D: ``B`` with ``m ≤ n``
        (``m < n`` for non-stabilizable agents, Theorem 4).

    Returns
    -------
    Agents
        Diagonal form (never expanded to matrices) or full form.

    Raises
    ------
    InvalidInputError
        Mixed 1-D/2-D input, wrong shapes, non-finite entries, some ``bᵢ = 0``
        (named in ``details["nodes"]``).
    """
    if isinstance(a_or_A, Agents):
        if b_or_B is not None:
            raise InvalidInputError("pass either an Agents object or a and b, not both.")
        return a_or_A
    if b_or_B is None:
        raise InvalidInputError("b (or B) is missing: give the agents' input gains.")
    a_dim = np.ndim(a_or_A)
    b_dim = np.ndim(b_or_B)
    if a_dim == 1 and b_dim == 1:
        a = as_vector("a", a_or_A)
        b = as_vector("b", b_or_B, length=a.size)
        zero = np.flatnonzero(b == 0)
        if zero.size:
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
