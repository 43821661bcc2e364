"""Cost of refusing booleans inside numeric JSON arrays (service.wire, review finding S3-2).

``_numeric`` reads a plain JSON list with ``numpy.asarray`` and then looks
for a ``bool`` element (``bool in map(type, ...)``).  The baseline, measured
in the same run, is the conversion alone (what ``_numeric`` did before).
Large arrays normally arrive in the binary form or packed by the decoder
process as numpy arrays, which skip both; plain lists are the small-body path.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import median_time, report, table  # noqa: E402

from service import wire  # noqa: E402


def _conversion_only(value: list) -> np.ndarray:
    """``decode_real`` of a plain list as it was before the boolean check."""
    arr = np.asarray(value)
    assert arr.dtype.kind in "iuf"
    arr = arr.astype(np.float64, copy=False)
    wire._check_finite(arr, "x")
    return arr


def main() -> None:
    rng = np.random.default_rng(0)
    cases = {
        "10⁶ floats (flat)": rng.standard_normal(10**6).tolist(),
        "10⁶ ints (flat)": rng.integers(-5, 5, 10**6).tolist(),
        "1000 × 1000 floats (nested)": rng.standard_normal((1000, 1000)).tolist(),
        "10⁴ floats (flat)": rng.standard_normal(10**4).tolist(),
    }
    rows = []
    for name, value in cases.items():
        base = median_time(lambda v=value: _conversion_only(v), repeats=5)
        new = median_time(lambda v=value: wire.decode_real(v, "x"), repeats=5)
        rows.append([name, 1e3 * base, 1e3 * new, new / base])
    body = table(["plain JSON list", "before (ms)", "with the boolean check (ms)", "ratio"], rows)
    body += (
        "\n\nBefore: numpy's conversion and the finiteness check, as decode_real did "
        "them; the second column adds the boolean check. The machine is shared with other "
        "test runs: timings are noisy, the ratio less so."
    )
    report("wire", "Boolean check of plain numeric lists", body)


if __name__ == "__main__":
    main()
