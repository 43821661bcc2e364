"""The closed-form topologies, one registry entry each (docs/theory.md §4).

A :class:`ClosedForm` holds everything the designer knows about one topology:
its builder (formation ``f`` → :class:`~designer.topologies.StructuredLoop`,
O(n), sparse), the structural verifier of its closed loop
(:mod:`designer.structural_checks`), whether it is a directed tree (hierarchical
groups and levels need a unique root) and the simulation fast path that solves
its trajectories in closed form (:mod:`designer.simulate`).  Everything that
lists topologies — :data:`TOPOLOGIES` of :func:`designer.formation`,
hierarchical synthesis, the service's request schemas — is derived from
:data:`CLOSED_FORMS`; adding a topology is a builder in
:mod:`designer.topologies` and one entry here.

Examples
--------
>>> from designer.closed_forms import CLOSED_FORMS, TOPOLOGIES, TREES
>>> TOPOLOGIES
('star', 'cycle', 'line', 'tree', 'custom')
>>> TREES
('star', 'line', 'tree')
>>> CLOSED_FORMS["cycle"].trajectory
'cycle'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import topologies
from .design import Verification
from .errors import InvalidInputError
from .structural_checks import _verify_cycle, _verify_tree
from .topologies import StructuredLoop

__all__ = ["ClosedForm", "CLOSED_FORMS", "TOPOLOGIES", "TREES", "closed_form"]

#: ``build(f, eigenvalues, margin, parent, root) -> StructuredLoop``
Builder = Callable[[np.ndarray, Any, float, Any, "int | None"], StructuredLoop]
#: ``verify(M, M0, loop, tol, real, rounding) -> Verification``
Verifier = Callable[..., Verification]


@dataclass(frozen=True)
class ClosedForm:
    """One closed-form topology: how to build it, verify it and simulate it."""

    #: the name callers pass as ``topology=``
    name: str
    #: the closed loop for a formation ``f`` (argument rules of the topology included)
    build: Builder
    #: Problem 1 on the realised closed loop, read off the structure
    verify: Verifier
    #: a directed spanning tree (one root; block-triangular when composed)
    is_tree: bool
    #: the closed-form trajectory method of :func:`designer.simulate`, if any
    trajectory: str | None = None

    def structure(self, loop: StructuredLoop) -> dict[str, Any]:
        """The design's ``structure`` record (what :func:`designer.simulate` and the wire read)."""
        if not self.is_tree:
            return {"kind": self.name, "scale": loop.scale}
        return {
            "kind": "tree",
            "parent": loop.parent,
            "root": loop.root,
            "order": loop.order,
            "shape": loop.kind,
        }


def _no_parent(name: str, parent: Any) -> None:
    if parent is not None:
        raise InvalidInputError(f"parent= applies to topology='tree', not to {name!r}.")


def _no_eigenvalues(name: str, eigenvalues: Any, fixed_by: str) -> None:
    if eigenvalues is not None:
        raise InvalidInputError(
            f"the {name}'s eigenvalues are fixed by its structure ({fixed_by}); set the "
            "convergence rate with margin= instead, or use topology='tree'."
        )


def _star(f: np.ndarray, eigenvalues: Any, margin: float, parent: Any, root: int | None) -> Any:
    _no_parent("star", parent)
    return topologies.star(f, eigenvalues, root=0 if root is None else root, margin=margin)


def _tree(f: np.ndarray, eigenvalues: Any, margin: float, parent: Any, root: int | None) -> Any:
    if parent is None:
        raise InvalidInputError(
            "topology='tree' needs parent= (parent[i] is the agent i listens to, −1 for the "
            "root); designer.spanning_tree builds one from allowed edges."
        )
    return topologies.tree(f, parent, eigenvalues, root=root, margin=margin)


def _cycle(f: np.ndarray, eigenvalues: Any, margin: float, parent: Any, root: int | None) -> Any:
    _no_parent("cycle", parent)
    _no_eigenvalues("cycle", eigenvalues, "s(ωᵏ − 1)")
    if root not in (None, 0):
        raise InvalidInputError("a cycle has no root; leave root unset.")
    return topologies.cycle(f, margin=margin)


def _line(f: np.ndarray, eigenvalues: Any, margin: float, parent: Any, root: int | None) -> Any:
    _no_parent("line", parent)
    _no_eigenvalues("line", eigenvalues, "−margin, one Jordan chain")
    order = None
    if root is not None:
        r = topologies._node("root", root, f.size)
        order = [r, *[i for i in range(f.size) if i != r]]
    return topologies.line(f, margin=margin, order=order)


#: every closed-form topology, in the order the documentation lists them
CLOSED_FORMS: dict[str, ClosedForm] = {
    c.name: c
    for c in (
        ClosedForm("star", _star, _verify_tree, is_tree=True, trajectory="star"),
        ClosedForm("cycle", _cycle, _verify_cycle, is_tree=False, trajectory="cycle"),
        ClosedForm("line", _line, _verify_tree, is_tree=True),
        ClosedForm("tree", _tree, _verify_tree, is_tree=True),
    )
}

#: the ``topology=`` values of :func:`designer.formation`: the closed forms, then ``custom``
TOPOLOGIES: tuple[str, ...] = (*CLOSED_FORMS, "custom")

#: the closed forms that are directed trees (hierarchical groups and leader levels)
TREES: tuple[str, ...] = tuple(name for name, c in CLOSED_FORMS.items() if c.is_tree)


def closed_form(name: str) -> ClosedForm:
    """The registry entry of ``name`` (:class:`~designer.errors.InvalidInputError` if none)."""
    try:
        return CLOSED_FORMS[name]
    except (KeyError, TypeError):
        raise InvalidInputError(
            f"topology must be one of {', '.join(TOPOLOGIES)}, got {name!r}."
        ) from None
