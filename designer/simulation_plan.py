"""What a design offers the simulator: its closed loop, eigenstructure and problem.

:func:`_plan` reads a design once for :func:`designer.simulate`; the solution
methods (:mod:`designer.trajectory_solutions`) and the metrics
(:mod:`designer.trajectory_metrics`) work on the :class:`_Plan`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ._linalg import (
    column_scales,
    factor_eigenvectors,
)
from .assign import Assignment
from .design import FormationDesign
from .errors import InvalidInputError
from .topologies import StructuredLoop

#: entries of the closed loop this far below its scale are rounding, not edges
_ROUNDING = 64 * np.finfo(float).eps


#: samples are processed in blocks of about this many complex numbers, so that the
#: temporaries of the closed forms stay a small fraction of the returned states
_CHUNK = 1 << 21


def _chunks(samples: int, n: int) -> list[slice]:
    rows = max(1, _CHUNK // max(n, 1))
    return [slice(k, min(k + rows, samples)) for k in range(0, samples, rows)]


@dataclass
class _Plan:
    n: int
    closed_loop: np.ndarray | sp.sparray
    problem: str | None
    formation: np.ndarray | None
    eigenvectors: np.ndarray | None
    eigenvalues: np.ndarray | None
    block_sizes: np.ndarray | None
    structure: dict[str, Any]
    extras: dict[str, Any]
    left_eigenvector: np.ndarray | None
    tolerance: float
    design: Any
    factors: tuple[tuple[np.ndarray, np.ndarray], float] | None = None
    scaled: np.ndarray | None = None
    column_scale: np.ndarray | None = None

    def scaled_eigenvectors(self) -> np.ndarray:
        """``V D``: the columns scaled by powers of two, one scale per Jordan block.

        ``D`` is constant inside each block, so ``D e^{Jt} D⁻¹ = e^{Jt}`` and
        ``x(t) = (V D) e^{Jt} (V D)⁻¹ x(0)``: the modal solution is the same, but its
        conditioning is that of the equilibrated columns (a formation column of
        size 1e150 next to unit vectors is no reason for a poor cond(V)).
        """
        if self.scaled is None:
            assert self.eigenvectors is not None
            self.column_scale = column_scales(self.eigenvectors, self.block_sizes)
            self.scaled = self.eigenvectors * self.column_scale[np.newaxis, :]
        return self.scaled

    def factor(self) -> tuple[tuple[np.ndarray, np.ndarray], float]:
        """One LU of ``V D`` and its condition estimate, computed once."""
        if self.factors is None:
            self.factors = factor_eigenvectors(self.scaled_eigenvectors())
        return self.factors


def _plan(design: Any) -> _Plan:
    if isinstance(design, FormationDesign):
        V = None if design.eigenvectors is None else np.asarray(design.eigenvectors, complex)
        lam = None if design.eigenvalues is None else np.asarray(design.eigenvalues, complex)
        sizes = np.asarray(design.block_sizes, dtype=np.int64) if design.block_sizes else None
        if V is not None and (
            lam is None or V.shape != (design.n, design.n) or lam.size != design.n
        ):
            V = None  # an eigenstructure that does not describe the whole loop is not usable
        if V is not None and (sizes is None or int(sizes.sum()) != design.n):
            sizes = np.ones(design.n, dtype=np.int64)
        return _Plan(
            n=design.n,
            closed_loop=design.closed_loop,
            problem=design.problem,
            formation=np.asarray(design.formation, complex),
            eigenvectors=V,
            eigenvalues=lam,
            block_sizes=sizes,
            structure=dict(design.structure),
            extras=dict(design.extras),
            left_eigenvector=design.verification.left_eigenvector,
            tolerance=float(design.verification.tolerance),
            design=design,
        )
    if isinstance(design, Assignment):
        return _Plan(
            n=design.n,
            closed_loop=design.closed_loop,
            problem=None,
            formation=None,
            eigenvectors=np.asarray(design.eigenvectors, complex),
            eigenvalues=np.asarray(design.eigenvalues, complex),
            block_sizes=np.asarray(design.block_sizes, dtype=np.int64),
            structure={"kind": "dense"},
            extras={},
            left_eigenvector=None,
            tolerance=float(design.tolerance),
            design=design,
        )
    if isinstance(design, StructuredLoop):
        return _Plan(
            n=design.n,
            closed_loop=design.closed_loop,
            problem="scalable",
            formation=np.asarray(design.formation, complex),
            eigenvectors=None,
            eigenvalues=None,
            block_sizes=None,
            structure={"kind": design.kind, "parent": design.parent, "root": design.root},
            extras={},
            left_eigenvector=design.left_eigenvector(),
            tolerance=1e-9,
            design=design,
        )
    raise InvalidInputError(
        f"simulate needs a designer.FormationDesign, Assignment or StructuredLoop, got "
        f"{type(design).__name__}; build one with designer.assign or a formation function."
    )
