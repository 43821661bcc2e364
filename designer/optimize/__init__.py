"""Convex models for topology design: cvxpy with the Clarabel solver (docs/theory.md §5, §6).

Three design families, one module each:

- :mod:`.eigenvalues` — :func:`choose_eigenvalues`: with the eigenvectors ``V``
  fixed, pick the eigenvalues so that requested edges are absent (Theorem 2:
  ``M[i, j] = c_ij · λ`` is linear in ``λ``); an LP/SOCP (docs/theory.md §6).
- :mod:`.repair` — :func:`convex_repair`: the smallest change of a gain that
  removes forbidden edges with ``M f = 0`` exact and a stability certificate
  with decay rate ``α`` (docs/theory.md §5).
- :mod:`.design` — :func:`design_topology`: a formation gain whose graph uses
  only allowed edges: a spanning tree of the allowed graph in closed form
  (docs/theory.md §4), then improved inside the allowed set under a certificate.

The certificates are objects in :mod:`.certificates` (one class each, one
registry used by the library, the service's schemas and the clients): the
sparse scaled Gershgorin certificate (:mod:`.sparse_gershgorin`, O(edges + n),
large teams) and the dense ones of small problems (:mod:`.dense`: Gershgorin in
the nominal eigen-coordinates, the Lyapunov LMI).

Every model is solved by cvxpy with ``solver=cp.CLARABEL`` named explicitly.
A solution is used only when the status is in ``cp.settings.SOLUTION_PRESENT``
and the returned numbers pass the checks recomputed on them
(:mod:`designer.verification`); a solver that stops short is reported
(``improved: False`` and the status in the notes), never passed off as optimised.

cvxpy is imported only by the modules that build models; this package loads
them on first use of a public name.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = [
    "EigenvalueChoice",
    "choose_eigenvalues",
    "convex_repair",
    "design_topology",
    "OBJECTIVES",
    "CERTIFICATES",
]

#: public name → the submodule that defines it (imported on first use: no cvxpy at import)
_WHERE = {
    "EigenvalueChoice": "eigenvalues",
    "choose_eigenvalues": "eigenvalues",
    "convex_repair": "repair",
    "design_topology": "design",
    "OBJECTIVES": "_common",
    "CERTIFICATES": "certificates",
    # shared helpers that tests outside this package reach as designer.optimize._name
    "_tolerance": "_common",
    "_input_inverse": "_common",
}


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(list(globals()) + list(_WHERE))
