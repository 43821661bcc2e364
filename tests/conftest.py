"""Shared test configuration: a deterministic Hypothesis profile (as numpy and scipy use).

Jobs and kept designs of every application a test builds go to a temporary folder, never to
the checkout's ``formation-data`` (tests that look at the store give their own folder).
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from collections.abc import Iterator

import orjson
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "deterministic",
    derandomize=True,
    deadline=None,
    database=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("dev", deadline=None, max_examples=200)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "deterministic"))

if "FORMATION_DATA_DIR" not in os.environ:
    _data = tempfile.mkdtemp(prefix="formation-test-data-")
    os.environ["FORMATION_DATA_DIR"] = _data
    atexit.register(shutil.rmtree, _data, ignore_errors=True)


@pytest.fixture(autouse=True)
def _examples_stay_unchanged() -> Iterator[None]:
    """Fail the test that changes a shared example body in place (copy it first).

    The paper's examples are module-level data that later tests send as they are; a test
    that edits one changes what every later test sends (and can compare a request with
    itself).
    """
    from service.examples import EXAMPLES

    before = orjson.dumps([(e.name, e.body) for e in EXAMPLES])
    yield
    after = orjson.dumps([(e.name, e.body) for e in EXAMPLES])
    assert after == before, "this test changed a body of service.examples.EXAMPLES in place"
