"""The package imports without the web stack and exposes its public API."""

import subprocess
import sys


def test_designer_never_imports_the_web_stack():
    code = (
        "import sys, designer; "
        "bad = [m for m in ('fastapi', 'starlette', 'uvicorn', 'pydantic') if m in sys.modules]; "
        "print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_public_names_are_exported():
    import designer

    for name in designer.__all__:
        assert hasattr(designer, name), name
