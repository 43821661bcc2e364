"""The small designs of ``make load`` (the paper's n = 4…10 examples), one call each (issue 8).

Each design is the designer call behind one of the seven small requests of
``scripts/load.py`` (the bodies of ``service.examples``, decoded here and passed
to the designer directly: no HTTP, no validation models).  The baselines, of
the same n and measured in the same run: ``scipy.signal.place_poles`` on the
same agents (diagonal ``A``, ``B``; real distinct poles, since it places
eigenvalues only) and one bare ``scipy.linalg.solve`` of an n×n complex system
(with ``numpy.linalg.solve`` beside it: scipy's solve goes through ``?getrs``,
which OpenBLAS runs on its thread pool at any size, so on a busy machine it can
take milliseconds waiting for the pool; numpy's ``?gesv`` stays on one thread).

Reported: the median wall time of one call over many (after a warm-up) and the
process CPU time per call when calls are separated by short idle gaps, as a
server sees them — which is where a BLAS thread pool that spins after waking
shows up.  The machine is shared with other work: timings are noisy, ratios
less so.

    python benchmarks/bench_small.py
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg as sla
from scipy.signal import place_poles

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import median_time, report, table  # noqa: E402

import designer  # noqa: E402
from service.examples import EXAMPLES  # noqa: E402  (plain data, no web stack)

#: (label, example) — the SMALL list of scripts/load.py
SMALL = (
    ("assign square (n=4)", "square"),
    ("assign pentagon (n=5)", "pentagon"),
    ("formation star (n=5)", "pentagon_star"),
    ("formation custom (n=5)", "pentagon_formation"),
    ("rigid (n=5)", "rigid_pentagon"),
    ("hierarchical (n=10)", "hierarchical_decagon"),
    ("predict (n=4)", "predict_square"),
)
REPEATS = 200
GAP_CALLS = 60
GAP = 0.002  # seconds of idle time between the calls of the CPU measurement
SETTLE = 0.5  # seconds of rest after scipy's solve, until the BLAS threads it woke sleep


def _array(value: Any) -> Any:
    """A wire value (lists, or ``{"re", "im"}``) as a numpy array."""
    if isinstance(value, dict) and "re" in value:
        return np.asarray(value["re"], dtype=float) + 1j * np.asarray(value["im"], dtype=float)
    return np.asarray(value)


def _call(endpoint: str, body: dict[str, Any]) -> Callable[[], object]:
    """The designer call the service makes for ``body`` (defaults as in the request models)."""
    if endpoint == "/v1/assign":
        A, B = np.asarray(body["A"], float), np.asarray(body["B"], float)
        lam, V = _array(body["eigenvalues"]), _array(body["eigenvectors"])
        return lambda: designer.assign(A, B, lam, V)
    if endpoint == "/v1/topology/predict":
        lam, V = _array(body["eigenvalues"]), _array(body["eigenvectors"])
        return lambda: designer.predict_edges(lam, V)
    a, b = np.asarray(body["agents"]["a"], float), np.asarray(body["agents"]["b"], float)
    f = _array(body["formation"])
    if endpoint == "/v1/formations":
        options = {k: body[k] for k in ("topology", "margin") if k in body}
        for key in ("eigenvalues", "eigenvectors"):
            if key in body:
                options[key] = _array(body[key])
        return lambda: designer.formation(a, b, f, **options)
    if endpoint == "/v1/formations/rigid":
        lam = _array(body["eigenvalues"]).real
        return lambda: designer.rigid_formation(a, b, f, body["size"], eigenvalues=lam)
    if endpoint == "/v1/hierarchical":
        return lambda: designer.hierarchical(
            a, b, f, groups=body["groups"], local=body["local"], leaders=body["leaders"]
        )
    raise ValueError(f"no designer call for {endpoint}")


def _cpu_with_gaps(fn: Callable[[], object]) -> float:
    """Process CPU time per call (all threads) when calls are separated by idle gaps."""
    fn()
    start = time.process_time()
    for _ in range(GAP_CALLS):
        fn()
        time.sleep(GAP)
    return (time.process_time() - start) / GAP_CALLS


def _baselines(n: int) -> tuple[Callable[[], object], ...]:
    rng = np.random.default_rng(n)
    a = rng.normal(size=n)
    b = rng.uniform(0.5, 2.0, size=n)
    A, B = np.diag(a), np.diag(b)
    poles = -np.linspace(1.0, 3.0, n)
    M = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    W = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    return (
        lambda: place_poles(A, B, poles),
        lambda: sla.solve(M, W, check_finite=False),
        lambda: np.linalg.solve(M, W),
    )


def main() -> None:
    examples = {e.name: e for e in EXAMPLES}
    rows = []
    for label, name in SMALL:
        example = examples[name]
        body = {k: v for k, v in example.body.items() if k not in ("simulate", "render")}
        call = _call(example.endpoint, body)
        result: Any = call()
        n = int(result.n if hasattr(result, "n") else result.closed_loop.shape[0])
        pp, solve, np_solve = _baselines(n)
        # scipy's solve last, then a pause: the OpenBLAS threads it wakes spin for a while
        # and would be charged to whatever runs next
        cpu_call, cpu_pp = _cpu_with_gaps(call), _cpu_with_gaps(pp)
        t_call, t_pp = median_time(call, REPEATS), median_time(pp, REPEATS)
        t_np_solve, t_solve = median_time(np_solve, REPEATS), median_time(solve, REPEATS)
        time.sleep(SETTLE)
        rows.append(
            [
                label,
                n,
                t_call * 1e3,
                t_pp * 1e3,
                t_solve * 1e3,
                t_np_solve * 1e3,
                t_call / t_pp,
                t_call / t_solve,
                t_call / t_np_solve,
                cpu_call * 1e3,
                cpu_pp * 1e3,
            ]
        )
    headers = [
        "design",
        "n",
        "call (ms)",
        "place_poles (ms)",
        "scipy solve n×n (ms)",
        "numpy solve n×n (ms)",
        "call / place_poles",
        "call / scipy solve",
        "call / numpy solve",
        "CPU per call, idle gaps (ms)",
        "place_poles CPU, idle gaps (ms)",
    ]
    body = (
        f"Median wall time of one call over {REPEATS} (after a warm-up); CPU: process time "
        f"per call over {GAP_CALLS} calls separated by {GAP * 1e3:.0f} ms idle gaps (all "
        "threads, so a BLAS pool that spins after a call counts).  Baselines of the same n in "
        "the same run: scipy.signal.place_poles on diagonal agents with real poles, and one "
        "n×n complex solve (scipy.linalg.solve; numpy.linalg.solve).  Shared machine: noisy."
        "\n\n" + table(headers, rows)
    )
    report("small", "Small designs (the load test's n = 4…10 examples), one call each", body)


if __name__ == "__main__":
    main()
