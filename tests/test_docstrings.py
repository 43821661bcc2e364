"""The designer's docstrings: their examples run, and every public parameter is documented.

Like python-control's ``docstrings_test.py``: each function in ``designer.__all__``
has a numpydoc ``Parameters`` section naming every parameter of its signature,
and every ``>>>`` example in the designer's modules gives the output it shows.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import pkgutil
import re

import pytest

import designer

MODULES = sorted(info.name for info in pkgutil.iter_modules(designer.__path__, "designer."))
#: public functions whose parameters are not all documented yet: none left.  The list may
#: only shrink: a function documented since is a failure here until removed.
UNDOCUMENTED: frozenset[str] = frozenset()
PUBLIC = sorted(name for name in designer.__all__ if inspect.isfunction(getattr(designer, name)))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(module, name):
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"


def test_the_public_api_has_examples():
    with_examples = [n for n in PUBLIC if ">>>" in (getattr(designer, n).__doc__ or "")]
    assert len(with_examples) >= 5, with_examples


def _documented(doc: str) -> set[str]:
    """Names in the ``Parameters`` section: lines ``name : type`` or ``a, b : type``."""
    match = re.search(r"^\s*Parameters\n\s*-+\n(.*?)(?:^\s*\w[\w ]*\n\s*-+\n|\Z)", doc, re.S | re.M)
    if match is None:
        return set()
    names: set[str] = set()
    for line in match.group(1).splitlines():
        head = re.match(r"^\s{0,8}([*\w][\w, *]*?)\s*(?::|$)", line)
        if head and not line.startswith(" " * 9):
            names |= {n.strip().lstrip("*") for n in head.group(1).split(",")}
    return names


@pytest.mark.parametrize("name", PUBLIC)
def test_every_parameter_is_documented(name):
    function = getattr(designer, name)
    params = [
        p.name
        for p in inspect.signature(function).parameters.values()
        if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD) and not p.name.startswith("_")
    ]
    doc = inspect.getdoc(function) or ""
    missing = [p for p in params if p not in _documented(doc)]
    if name in UNDOCUMENTED:
        assert missing, f"designer.{name} is documented now: remove it from UNDOCUMENTED"
        pytest.xfail(f"not documented yet: {missing}")
    assert not missing, f"designer.{name}: parameters not in its docstring: {missing}"
