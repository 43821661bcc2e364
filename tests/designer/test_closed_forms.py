"""The topology registry is the one list of closed forms; whatever names a topology follows it."""

from __future__ import annotations

import importlib
import typing

import numpy as np
import pytest

import designer
from designer.closed_forms import CLOSED_FORMS, TOPOLOGIES, TREES, closed_form
from designer.errors import InvalidInputError

simulate_module = importlib.import_module("designer.simulate")
hierarchical_module = importlib.import_module("designer.hierarchical")


def _literal(function, name):
    hint = typing.get_type_hints(function)[name]
    (literal,) = [a for a in typing.get_args(hint) if a is not type(None)]
    return typing.get_args(literal)


def test_formation_hierarchical_and_simulate_take_their_names_from_the_registry():
    assert designer.TOPOLOGIES == TOPOLOGIES == (*CLOSED_FORMS, "custom")
    assert set(hierarchical_module.LOCAL_TOPOLOGIES) == {*TREES, "dense", "custom"}
    assert set(hierarchical_module.LEADER_TOPOLOGIES) == {*CLOSED_FORMS, "dense", "custom"}
    fast = {c.trajectory for c in CLOSED_FORMS.values() if c.trajectory}
    assert fast <= set(simulate_module.METHODS)
    assert set(simulate_module._FAST_DETECTORS) == fast


def test_the_service_schemas_and_the_client_offer_the_registry_names():
    from formation_client import _endpoints as client
    from service.schemas.formations import FormationRequest
    from service.schemas.hierarchical import HierarchicalRequest

    def schema_enum(model, field):
        return typing.get_args(model.model_fields[field].annotation)

    assert schema_enum(FormationRequest, "topology") == TOPOLOGIES
    local = tuple(t for t in hierarchical_module.LOCAL_TOPOLOGIES if t != "custom")
    leaders = tuple(t for t in hierarchical_module.LEADER_TOPOLOGIES if t != "custom")
    assert schema_enum(HierarchicalRequest, "local") == local
    assert schema_enum(HierarchicalRequest, "leaders") == leaders
    assert _literal(client.formation, "topology") == TOPOLOGIES
    assert _literal(client.hierarchical, "local") == local
    assert _literal(client.hierarchical, "leaders") == leaders


@pytest.mark.parametrize("name", list(CLOSED_FORMS))
def test_every_closed_form_converges_and_is_a_tree_when_it_says_so(name):
    rng = np.random.default_rng(7)
    n = 7
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    parent = np.array([-1, 0, 0, 1, 1, 2, 2]) if name == "tree" else None
    a, b = rng.uniform(-2, 2, n), rng.uniform(0.5, 2, n)
    design = designer.formation(a, b, f, topology=name, parent=parent, margin=0.7)
    assert design.verification.converges, design.verification.notes
    M = design.closed_loop.toarray()
    np.testing.assert_allclose(M @ f, 0, atol=1e-12 * np.abs(M).max() * np.abs(f).max())
    assert design.structure["kind"] == ("tree" if CLOSED_FORMS[name].is_tree else name)
    # a tree has exactly one root and n − 1 edges
    edges = design.graph.edges
    if CLOSED_FORMS[name].is_tree:
        assert len(design.graph.roots) == 1 and len(edges) == n - 1
    else:
        assert len(design.graph.roots) == n  # a cycle is strongly connected


def test_an_unknown_name_is_refused_with_the_choices():
    with pytest.raises(InvalidInputError, match=", ".join(TOPOLOGIES)):
        closed_form("spiral")
