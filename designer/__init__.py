"""formation-designer: formation-control gains by eigenstructure assignment.

The public API.  Agents are points in the complex plane with ``ẋ = A x + B u``;
a gain ``F`` gives the closed loop ``M = A + B F`` whose nonzero pattern is the
communication graph.  See docs/theory.md §1–§11 of the project documentation and
Motoyama & Cai, "Top-Down Synthesis of Multi-Agent Formation Control".
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

# -- formations (Problems 1–3) and general agents (Section IV) -----------------
from .agents import Agents, as_agents

# -- core (assign, graph) ------------------------------------------------------
from .assign import Assignment, ProjectedColumn, achievable_basis, assign, is_controllable
from .closed_forms import CLOSED_FORMS, TOPOLOGIES, ClosedForm
from .errors import (
    DesignError,
    IllConditionedError,
    InfeasibleDesignError,
    InvalidInputError,
    NotAchievableError,
    SolverError,
)
from .formations import formation
from .general_agents import (
    ConditionCheck,
    ConditionsReport,
    achievable_formations,
    check_conditions,
)

# -- core (graph) ----------------------------------------------------------------
from .graph import Graph, edge_coefficients, edge_offsets, graph_of, predict_edges

# -- hierarchical (designer/hierarchical.py) -------------------------------------
from .hierarchical import hierarchical

# -- parallel (designer/parallel.py: serial, process pool or Dask) ---------------
from .parallel import run_tasks

# -- teams: agents with their own dynamics (docs/theory.md §12) ------------------
from .realform import ControllerTable, RealForm, controller_table, real_form, real_matrix

# -- repair (designer/repair.py) -------------------------------------------------
from .repair import repair

# -- robustness (designer/robustness.py: link failures, sweeps) -----------------
from .robustness import LinkFailureStudy, link_failures

# -- simulate (designer/simulate.py; pictures: `from designer import plot`) -----
# (scipy.integrate is imported by the ODE path only)
from .simulate import Trajectory, simulate
from .team import (
    AgentModel,
    Team,
    agent_model,
    as_team,
    double_integrator,
    first_order,
    integrator_chain,
)
from .team_custom import predict_agent_graph, team_circular_motion, team_rigid_formation
from .team_design import TeamDesign, team_formation, team_hierarchical
from .team_graph import AgentGraph, agent_graph
from .team_local import LocalGain
from .team_simulate import TeamTrajectory, simulate_team

# -- topologies (structured closed forms, docs/theory.md §4) ------------------------------
from .topologies import (
    StructuredLoop,
    cycle,
    gain_from_closed_loop,
    line,
    spanning_tree,
    star,
    tree,
)
from .two_leaders import RigidControl, circular_motion, rigid_formation, rigid_vector_field

# -- imported on first use (module __getattr__, PEP 562) ------------------------
# optimize builds convex models with cvxpy (seconds to import), the affine designs use
# scipy.spatial (half of `import designer`): `import designer` and every worker start do
# not pay for them until a name below is used.
_LAZY = {
    # affine formations in d dimensions (designer/affine.py, anchors.py: scipy.spatial)
    "AffineDesign": "affine",
    "AffineMap": "affine",
    "AffineVerification": "affine",
    "affine_formation": "affine",
    "similar_copy": "affine",
    "AnchorPlan": "anchors",
    "AffineTrajectory": "affine_simulate",
    "simulate_affine": "affine_simulate",
    "AffineTeamDesign": "affine_team",
    "affine_team_formation": "affine_team",
    # optimize (designer/optimize: cvxpy + Clarabel, docs/theory.md §5, §6)
    "EigenvalueChoice": "optimize",
    "choose_eigenvalues": "optimize",
    "convex_repair": "optimize",
    "design_topology": "optimize",
}

if TYPE_CHECKING:
    from .affine import AffineDesign, AffineMap, AffineVerification, affine_formation, similar_copy
    from .affine_simulate import AffineTrajectory, simulate_affine
    from .affine_team import AffineTeamDesign, affine_team_formation
    from .anchors import AnchorPlan
    from .optimize import EigenvalueChoice, choose_eigenvalues, convex_repair, design_topology


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'designer' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__version__ = "0.1.0"

__all__ = [
    "__version__",
    # core
    "Assignment",
    "ProjectedColumn",
    "achievable_basis",
    "assign",
    "is_controllable",
    "Graph",
    "graph_of",
    "predict_edges",
    "edge_coefficients",
    "edge_offsets",
    # topologies
    "StructuredLoop",
    "star",
    "cycle",
    "line",
    "tree",
    "spanning_tree",
    "gain_from_closed_loop",
    # formations and general agents
    "TOPOLOGIES",
    "CLOSED_FORMS",
    "ClosedForm",
    "Agents",
    "as_agents",
    "formation",
    "rigid_formation",
    "circular_motion",
    "rigid_vector_field",
    "RigidControl",
    "check_conditions",
    "achievable_formations",
    "ConditionCheck",
    "ConditionsReport",
    # hierarchical
    "hierarchical",
    # optimize
    "EigenvalueChoice",
    "choose_eigenvalues",
    "convex_repair",
    "design_topology",
    # parallel
    "run_tasks",
    # repair
    "repair",
    # robustness
    "LinkFailureStudy",
    "link_failures",
    # simulate
    "Trajectory",
    "simulate",
    # affine formations (d = 2, 3)
    "affine_formation",
    "similar_copy",
    "AffineDesign",
    "AffineMap",
    "AffineVerification",
    "AnchorPlan",
    "simulate_affine",
    "AffineTrajectory",
    "affine_team_formation",
    "AffineTeamDesign",
    # teams
    "AgentModel",
    "Team",
    "as_team",
    "agent_model",
    "first_order",
    "double_integrator",
    "integrator_chain",
    "LocalGain",
    "TeamDesign",
    "team_formation",
    "team_hierarchical",
    "AgentGraph",
    "agent_graph",
    "predict_agent_graph",
    "team_rigid_formation",
    "team_circular_motion",
    "TeamTrajectory",
    "simulate_team",
    "RealForm",
    "real_form",
    "real_matrix",
    "ControllerTable",
    "controller_table",
    # errors
    "DesignError",
    "InvalidInputError",
    "NotAchievableError",
    "IllConditionedError",
    "InfeasibleDesignError",
    "SolverError",
]
