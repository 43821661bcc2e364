"""The lock file `make` installs from, and the pyproject.toml it was compiled from.

``requirements/dev.lock`` pins, with hashes, every package of the environment ``make`` builds:
the runtime dependencies, the ``dev`` extra and the build backend of the editable install.
``make lock`` compiles it with pip-compile and then runs ``python scripts/lock.py stamp``,
which writes into its header a sha256 of the dependency lists of pyproject.toml
(:func:`inputs_digest`) and refuses a lock that names a path or an index of the machine it was
compiled on.  ``tests/test_lock.py`` recomputes the digest, so a dependency added to
pyproject.toml without re-locking fails the tests with "run make lock".

Only the standard library is imported here: ``make lock`` runs this with the Python of the
pip-tools venv, before the project's venv exists.
"""

from __future__ import annotations

import hashlib
import json
import re
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"
LOCK = ROOT / "requirements" / "dev.lock"
#: the optional-dependencies extra the lock holds besides the runtime dependencies
EXTRA = "dev"
DIGEST_PREFIX = "# pyproject-dependencies-sha256: "
_NOTE = (
    "# (sha256 of build-system.requires, requires-python, dependencies and the dev extra of\n"
    "# pyproject.toml, written by make lock and checked by tests/test_lock.py; compiled for\n"
    "# CPython 3.11 on Linux x86_64; make installs it with pip alone: --require-hashes --no-deps)\n"
)
#: what a lock must not carry: an index, find-links or trusted-host option, a file: URL or
#: an absolute path (each is a fact of the machine it was compiled on)
_MACHINE = re.compile(
    r"^\s*(-i\b|--index-url|--extra-index-url|-f\b|--find-links|--trusted-host)"
    r"|file:/|(^|[\s=@])\.{0,2}/[A-Za-z]",
    re.MULTILINE,
)


def locked_inputs(pyproject_text: str) -> dict[str, object]:
    """The parts of pyproject.toml the lock is compiled from (order of each list ignored)."""
    data = tomllib.loads(pyproject_text)
    project = data["project"]
    extras = project.get("optional-dependencies", {})
    return {
        "build-system.requires": sorted(data["build-system"]["requires"]),
        "requires-python": project.get("requires-python", ""),
        "dependencies": sorted(project.get("dependencies", [])),
        f"optional-dependencies.{EXTRA}": sorted(extras.get(EXTRA, [])),
    }


def inputs_digest(pyproject_text: str) -> str:
    """sha256 of :func:`locked_inputs` in a canonical JSON form."""
    canonical = json.dumps(locked_inputs(pyproject_text), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(canonical.encode()).hexdigest()


def recorded_digest(lock_text: str) -> str | None:
    """The digest ``make lock`` wrote into the lock's header, or None."""
    for line in lock_text.splitlines():
        if line.startswith(DIGEST_PREFIX):
            return line[len(DIGEST_PREFIX) :].strip()
    return None


def machine_lines(lock_text: str) -> list[str]:
    """The lines of the lock that name an index, a path or a file of some machine."""
    return [line for line in lock_text.splitlines() if _MACHINE.search(line)]


def stamp(lock: Path = LOCK, pyproject: Path = PYPROJECT) -> None:
    """Write the digest of ``pyproject`` into the header of ``lock`` (replacing an old one)."""
    text = lock.read_text()
    bad = machine_lines(text)
    if bad:
        sys.exit(
            f"{lock.name} names this machine's indexes or paths; compile it with "
            "--no-emit-index-url --no-emit-find-links (make lock does):\n  " + "\n  ".join(bad)
        )
    lines = text.splitlines(keepends=True)
    note = set(_NOTE.splitlines(keepends=True))
    kept = [line for line in lines if not line.startswith(DIGEST_PREFIX) and line not in note]
    header = 0
    while header < len(kept) and kept[header].startswith("#"):
        header += 1
    digest = f"{DIGEST_PREFIX}{inputs_digest(pyproject.read_text())}\n"
    lock.write_text("".join(kept[:header] + [digest, _NOTE] + kept[header:]))


if __name__ == "__main__":
    if sys.argv[1:] != ["stamp"]:
        sys.exit("usage: python scripts/lock.py stamp")
    stamp()
