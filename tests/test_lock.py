"""requirements/dev.lock agrees with pyproject.toml, is complete, and is what .venv holds.

``make`` installs the lock with ``pip install --require-hashes --no-deps``: nothing is resolved
at install time, so a requirement missing from the lock would simply be absent.  These tests
read pyproject.toml and the lock independently (with ``packaging``) and check that every
requirement is pinned within its range, that every locked package's own requirements are
locked too, and that the lock was compiled from this pyproject.toml (the digest in its header).
"""

from __future__ import annotations

import importlib.metadata
import re
import tomllib
from dataclasses import dataclass

import pytest
from packaging.markers import default_environment
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

from scripts.lock import (
    EXTRA,
    LOCK,
    PYPROJECT,
    inputs_digest,
    machine_lines,
    recorded_digest,
)

RELOCK = "run make lock (then make, which rebuilds .venv from the lock)"
_PIN = re.compile(
    r"^(?P<name>[A-Za-z0-9][A-Za-z0-9._-]*)(\[(?P<extras>[^\]]*)\])?==(?P<version>\S+)"
)


@dataclass(frozen=True)
class Pin:
    version: Version
    extras: frozenset[str]
    hashes: int


def read_lock(text: str) -> dict[str, Pin]:
    """Each pinned package of a pip-compile lock: version, extras and number of hashes."""
    pins: dict[str, Pin] = {}
    name = None
    for line in text.splitlines():
        match = _PIN.match(line)
        if match:
            name = canonicalize_name(match["name"])
            extras = frozenset(e.strip() for e in (match["extras"] or "").split(",") if e.strip())
            pins[name] = Pin(Version(match["version"]), extras, 0)
        elif name and line.strip().startswith("--hash=sha256:"):
            pin = pins[name]
            pins[name] = Pin(pin.version, pin.extras, pin.hashes + 1)
        elif not line.startswith(" "):
            name = None
    return pins


def applies(req: Requirement, extra: str = "") -> bool:
    """Whether ``req`` is needed here (its marker on this interpreter, with ``extra``)."""
    if req.marker is None:
        return True
    env: dict[str, str] = dict(default_environment())
    env["extra"] = extra
    return req.marker.evaluate(env)


def mismatches(reqs: list[Requirement], pins: dict[str, Pin], who: str) -> list[str]:
    """What of ``reqs`` (asked for by ``who``) the lock leaves out or pins outside its range."""
    problems = []
    for req in reqs:
        pin = pins.get(canonicalize_name(req.name))
        if pin is None:
            problems.append(f"{who} asks for {req}, which the lock does not pin")
        elif not req.specifier.contains(pin.version, prereleases=True):
            problems.append(f"{who} asks for {req}, the lock pins {req.name}=={pin.version}")
        elif not req.extras <= pin.extras:
            problems.append(f"{who} asks for {req}, the lock pins {req.name} without those extras")
    return problems


@pytest.fixture(scope="module")
def pyproject() -> dict:
    return tomllib.loads(PYPROJECT.read_text())


@pytest.fixture(scope="module")
def pins() -> dict[str, Pin]:
    return read_lock(LOCK.read_text())


def test_the_lock_was_compiled_from_this_pyproject():
    recorded = recorded_digest(LOCK.read_text())
    assert recorded is not None, f"{LOCK.name} has no pyproject digest in its header: {RELOCK}"
    assert recorded == inputs_digest(PYPROJECT.read_text()), (
        f"pyproject.toml's dependency lists changed since {LOCK.name} was compiled: {RELOCK}"
    )


def test_the_digest_follows_the_dependency_lists_and_nothing_else():
    text = PYPROJECT.read_text()
    assert "\ndependencies = [\n" in text
    added = text.replace("\ndependencies = [\n", '\ndependencies = [\n    "six>=1",\n', 1)
    assert inputs_digest(added) != inputs_digest(text)
    assert inputs_digest(text + '\n[tool.example]\nkey = "value"\n') == inputs_digest(text)


def test_every_requirement_of_pyproject_is_pinned_within_its_range(pyproject, pins):
    project = pyproject["project"]
    groups = {
        "[project].dependencies": project["dependencies"],
        f"the {EXTRA} extra": project["optional-dependencies"][EXTRA],
        "[build-system].requires": pyproject["build-system"]["requires"],
    }
    problems = []
    for who, lines in groups.items():
        reqs = [req for req in map(Requirement, lines) if applies(req)]
        problems += mismatches(reqs, pins, who)
    assert not problems, "\n".join(problems + [RELOCK])


def test_every_locked_package_has_its_own_requirements_locked(pins):
    # the lock is installed with --no-deps: its set must be closed under Requires-Dist
    problems = []
    for name, pin in pins.items():
        if _installed_version(name) is None:
            problems.append(f"{name} is locked but not installed in this venv")
            continue
        reqs = [
            req
            for req in map(Requirement, importlib.metadata.requires(name) or [])
            if applies(req) or any(applies(req, extra) for extra in pin.extras)
        ]
        problems += mismatches(reqs, pins, f"{name}=={pin.version}")
    assert not problems, "\n".join(problems + [RELOCK])


def test_the_venv_holds_the_locked_versions(pins):
    installed = {name: _installed_version(name) for name in pins}
    wrong = {
        name: version or "missing"
        for name, version in installed.items()
        if version is None or Version(version) != pins[name].version
    }
    assert not wrong, f"the venv differs from {LOCK.name}: {wrong}; run make (it rebuilds .venv)"


def test_the_lock_is_hashed_and_names_no_machine(pins):
    text = LOCK.read_text()
    assert machine_lines(text) == [], f"{LOCK.name} names an index or a path: {RELOCK}"
    assert {name for name, pin in pins.items() if pin.hashes == 0} == set()
    assert {"numpy", "fastapi", "hatchling"} <= set(pins)


def _installed_version(name: str) -> str | None:
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return None
