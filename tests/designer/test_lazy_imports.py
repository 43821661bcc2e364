"""`import designer` loads neither cvxpy nor the other heavy optional stacks (issue 18).

Every CLI call and every service worker start pays for what `import designer`
imports; cvxpy alone took seconds.  The convex names are resolved on first use
(module ``__getattr__``), networkx only by ``Graph.to_networkx``, scipy.integrate
only by the ODE path of ``simulate``.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("cvxpy", "networkx", "matplotlib", "scipy.integrate", "scipy.spatial")


def _loaded_after(code: str) -> dict[str, bool]:
    report = f"print(json.dumps({{m: m in sys.modules for m in {HEAVY!r}}}))"
    probe = f"{code}\nimport json, sys\n{report}"
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, timeout=120
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_import_designer_loads_no_heavy_stack():
    assert _loaded_after("import designer") == dict.fromkeys(HEAVY, False)


def test_a_small_design_loads_no_convex_solver():
    code = (
        "import numpy as np, designer\n"
        "designer.formation(np.zeros(4), np.ones(4), np.array([1, 1j, -1, -1j]), topology='star')\n"
        "designer.assign(np.zeros((2, 2)), np.eye(2), [0, -1], [[1, 0], [1, 1]])"
    )
    loaded = _loaded_after(code)
    assert not loaded["cvxpy"] and not loaded["networkx"]


@pytest.mark.parametrize(
    ("names", "module"),
    [
        (("design_topology", "convex_repair", "choose_eigenvalues", "EigenvalueChoice"), "cvxpy"),
        (("affine_formation", "AffineDesign", "AnchorPlan", "similar_copy"), "scipy.spatial"),
    ],
)
def test_lazy_names_resolve_on_first_use(names, module):
    import designer

    for name in names:
        assert name in designer.__all__ and name in dir(designer), name
        assert getattr(designer, name) is not None
    # in a fresh process: the first of them loads the module, the others resolve from it
    code = "import designer\n" + "\n".join(f"designer.{name}" for name in names)
    assert _loaded_after(code)[module]


def test_the_ode_path_imports_scipy_integrate_when_asked():
    code = (
        "import numpy as np, designer\n"
        "d = designer.rigid_formation(np.zeros(3), np.ones(3), np.array([1, 1j, -1]), d=2)\n"
        "designer.simulate(d, np.array([0, 1, 2j]), np.linspace(0, 1, 5), method='ode')"
    )
    assert _loaded_after(code)["scipy.integrate"]


def test_unknown_attribute_is_an_attribute_error():
    import designer

    with pytest.raises(AttributeError, match="no_such_name"):
        designer.no_such_name  # noqa: B018


def test_to_networkx_imports_networkx_when_asked():
    code = (
        "import numpy as np, designer\n"
        "g = designer.graph_of(np.array([[0.0, 1.0], [0.0, -1.0]]))\n"
        "assert g.to_networkx().number_of_edges() == 1"
    )
    assert _loaded_after(code)["networkx"]
