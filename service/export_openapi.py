"""Write the OpenAPI document: ``python -m service.export_openapi openapi/openapi.json``.

The file is committed and a test fails when it differs from ``app.openapi()``
(run ``make openapi`` after changing a route or a schema).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

__all__ = ["render", "main"]


def render(document: dict[str, Any]) -> str:
    """The committed text form: sorted keys, two-space indent, UTF-8, final newline."""
    return json.dumps(document, indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m service.export_openapi OUTPUT.json", file=sys.stderr)
        return 2
    from .main import create_app
    from .settings import Settings

    # defaults only: the document must not depend on the environment
    document = create_app(Settings.model_construct()).openapi()
    path = Path(args[0])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render(document), encoding="utf-8")
    print(f"wrote {path} ({len(document['paths'])} paths)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
