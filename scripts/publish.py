"""Copy the latest ``make fuzz`` / ``make load`` / ``make fault`` results into the docs.

Each reliability script writes its table to ``scripts/results/<name>.md`` (not
committed: a run on one machine).  This script puts those tables between the
``<!-- results: <name> -->`` … ``<!-- /results -->`` markers of
``docs/reliability.md`` (the README links to that page; it keeps no copy).

    python -m scripts.publish             # every results file that exists
    python -m scripts.publish load fault  # only these
"""

from __future__ import annotations

import re
import sys

from scripts.server import ROOT

NAMES = ("fuzz", "load", "fault")
PAGE = ROOT / "docs" / "reliability.md"
BLOCK = re.compile(r"(<!-- results: (\w+) -->\n)(.*?)(\n<!-- /results -->)", re.S)


def results_body(name: str) -> str | None:
    """A results file without its heading line (None when the script has not run here)."""
    path = ROOT / "scripts" / "results" / f"{name}.md"
    if not path.exists():
        return None
    lines = path.read_text(encoding="utf-8").strip().splitlines()
    if lines and lines[0].startswith("#"):
        lines = lines[1:]
    return "\n".join(lines).strip()


def publish(names: tuple[str, ...] = NAMES) -> list[str]:
    """Update the page; returns the names that were published."""
    page = PAGE.read_text(encoding="utf-8")
    done: list[str] = []

    def fill(match: re.Match[str]) -> str:
        body = results_body(match.group(2)) if match.group(2) in names else None
        if body is None:
            return match.group(0)
        done.append(match.group(2))
        return match.group(1) + body + match.group(4)

    page = BLOCK.sub(fill, page)
    PAGE.write_text(page, encoding="utf-8")
    return done


def main(argv: list[str] | None = None) -> int:
    args = tuple(sys.argv[1:] if argv is None else argv)
    unknown = [a for a in args if a not in NAMES]
    if unknown:
        print(f"unknown results {unknown}; choose from {', '.join(NAMES)}", file=sys.stderr)
        return 2
    done = publish(args or NAMES)
    print(f"published {', '.join(done) or 'nothing'} into docs/reliability.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
