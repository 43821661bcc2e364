"""Exceptions raised by the designer.

Every error is a :class:`DesignError`, itself a :class:`ValueError`, so that
``except ValueError`` keeps working for callers who do not care about the
details (the pattern of python-control's ``control.exception``).  Each class
carries a stable machine-readable ``code`` which the service puts in its
problem+json answers, and the offending indices where there are some.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

__all__ = [
    "DesignError",
    "InvalidInputError",
    "NotAchievableError",
    "IllConditionedError",
    "InfeasibleDesignError",
    "SolverError",
]


class DesignError(ValueError):
    """Base class: the request was understood but cannot be designed as asked."""

    code = "design_error"

    def __init__(self, message: str, **details: Any) -> None:
        super().__init__(message)
        self.message = message
        self.details: dict[str, Any] = details

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly summary: ``code``, ``detail`` and the details."""
        return {"code": self.code, "detail": self.message, **self.details}


class InvalidInputError(DesignError):
    """Inputs of the wrong shape, non-finite values, inconsistent options."""

    code = "invalid_input"


class NotAchievableError(DesignError):
    """Some requested eigenvector columns cannot be assigned by state feedback.

    Attributes
    ----------
    columns : list of int
        0-based indices of the failing columns.
    residuals : list of float
        For each failing column, the relative distance of ``V J - A V`` from
        ``Im B`` (what ``B W = V J - A V`` misses).
    """

    code = "not_achievable"

    def __init__(
        self, message: str, columns: Sequence[int], residuals: Sequence[float], **details: Any
    ) -> None:
        super().__init__(
            message,
            columns=[int(c) for c in columns],
            residuals=[float(r) for r in residuals],
            **details,
        )
        self.columns = [int(c) for c in columns]
        self.residuals = [float(r) for r in residuals]


class IllConditionedError(DesignError):
    """The eigenvector matrix is singular or too ill-conditioned to trust ``F``."""

    code = "ill_conditioned"

    def __init__(self, message: str, condition: float, **details: Any) -> None:
        super().__init__(message, condition=float(condition), **details)
        self.condition = float(condition)


class InfeasibleDesignError(DesignError):
    """A design problem (convex model, allowed-edge set, …) has no solution."""

    code = "infeasible"


class SolverError(DesignError):
    """The convex solver stopped without a usable answer (time limit, numerical trouble)."""

    code = "solver_failed"
