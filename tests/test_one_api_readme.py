"""One API: the README's library example and its client example are the same lines.

The README shows one design twice, through ``designer`` and through
``formation_client`` (the service in this process, ``DesignerClient.local()``).
Here both blocks are read from the README, checked to differ only in who answers
(the import, the ``with`` line, ``designer.`` against ``client.``), run, and their
answers compared: the same gain and closed loop (to rounding: the client's numbers
crossed the JSON wire), the same edges, the same verdict and margin.
tests/clients/test_one_api.py pins the two signatures together for every endpoint.
"""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCK = re.compile(r"```python\n(.*?)```", re.S)


def _examples() -> tuple[str, str]:
    blocks = BLOCK.findall(README.read_text(encoding="utf-8"))
    library = [b for b in blocks if "designer.formation(agents, formation" in b]
    client = [b for b in blocks if "client.formation(agents, formation" in b]
    assert len(library) == 1 and len(client) == 1, "one library and one client example"
    return library[0], client[0]


def _shared(code: str) -> list[str]:
    """The lines that do the work, with the caller's name replaced by ``caller``."""
    lines = []
    for line in code.strip().splitlines():
        text = line.strip()
        if text.startswith(("import ", "from ", "with ")):
            continue
        lines.append(re.sub(r"\b(designer|client)\.", "caller.", text))
    return lines


def _run(code: str) -> dict:
    namespace: dict = {"__name__": "__readme__"}
    with contextlib.redirect_stdout(io.StringIO()):
        exec(compile(code, str(README), "exec"), namespace)
    return namespace


def _dense(x) -> np.ndarray:
    return np.asarray(x.toarray() if hasattr(x, "toarray") else x)


def test_the_two_examples_are_the_same_lines():
    library, client = _examples()
    assert _shared(library) == _shared(client)
    assert "import designer" in library and "DesignerClient.local()" in client


@pytest.fixture(scope="module")
def answers():
    library, client = _examples()
    return _run(library)["design"], _run(client)["design"]


def test_library_and_client_give_the_same_design(answers):
    mine, theirs = answers
    gain, wire_gain = _dense(mine.gain), _dense(theirs.gain)
    assert gain.shape == wire_gain.shape
    np.testing.assert_allclose(wire_gain, gain, rtol=1e-12, atol=1e-12 * np.abs(gain).max())
    loop, wire_loop = _dense(mine.closed_loop), _dense(theirs.closed_loop)
    np.testing.assert_allclose(wire_loop, loop, rtol=1e-12, atol=1e-12 * np.abs(loop).max())
    assert set(mine.graph.pairs) == set(theirs.graph.pairs)
    assert mine.graph.kind == theirs.graph.kind
    assert mine.verification.converges is theirs.verification.converges is True
    assert theirs.verification.margin == pytest.approx(mine.verification.margin, rel=1e-12)
    # the margin is recomputed here from the closed loop, not read off either answer
    spectrum = np.linalg.eigvals(loop)
    rest = spectrum[np.abs(spectrum) > 1e-9]
    assert -rest.real.max() == pytest.approx(mine.verification.margin, rel=1e-9)


def test_the_client_takes_every_form_of_the_agents_the_library_takes():
    """The same ``agents`` value goes to either side: the client's wire body is the same."""
    import designer
    from formation_client._endpoints import Options, agents_body

    opts = Options(binary_threshold=10**9)
    a, b = [1.6, 4.7, 3.0, -0.7, -4.2], [0.2, 1.5, -0.5, -3.3, -3.7]
    forms = [(a, b), [a, b], {"a": a, "b": b}, designer.as_agents(a, b)]
    bodies = [agents_body(form, opts) for form in forms]
    assert all(body == bodies[0] for body in bodies), bodies
    assert bodies[0]["kind"] == "diagonal"
    A, B = np.diag(a), np.eye(5)
    matrices = ((A, B), {"A": A, "B": B}, designer.as_agents(A, B))
    full = [agents_body(form, opts) for form in matrices]
    assert all(body == full[0] for body in full) and full[0]["kind"] == "matrix"
    for form in forms:  # and the library reads them all as the same agents
        np.testing.assert_array_equal(designer.as_agents(form).b, b)
