"""Batch speed and memory: the 100-case sweep, cost against duration, peak memory.

Prints a table (or JSON with ``--json``):
- a 100-case sweep (10 roll amplitudes x 10 pre-tensions, damping law, 30 s each) with 1 and 2
  workers on the thread and process backends (and Dask's local cluster with ``--dask``);
- the cost of one run against simulated duration (10, 100, 1000 s), with the cost per simulated
  second, which must stay flat (linear growth);
- peak memory (tracemalloc, Python + NumPy allocations) of a 1000-s run and of the sweep, with
  and without the time series.
Usage: ``python benchmarks/bench_batch.py [--json] [--dask]``.
"""

from __future__ import annotations

import argparse
import json
import sys
import tracemalloc

import numpy as np

import cditm
from cditm.batch import grid, simulate_many
from timing import best_and_median


def _time(fn, repeat: int = 3) -> float:
    return best_and_median(fn, repeat)[0]


def _peak_mb(fn) -> float:
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--dask", action="store_true", help="also time Dask's LocalCluster")
    args = ap.parse_args()

    cases = grid(theta1y_amp=list(np.linspace(2.0, 8.0, 10)),
                 F1s=list(np.linspace(25.0, 54.0, 10)))
    cditm.simulate()  # warm the compiled kernels
    rows: list[dict] = []
    sweeps = [("threads", 1), ("threads", 2), ("processes", 2)]
    if args.dask:
        sweeps.append(("dask", 2))
    base = None
    for backend, workers in sweeps:
        wall = _time(lambda b=backend, w=workers: simulate_many(cases, backend=b, workers=w),
                     repeat=1 if backend in ("processes", "dask") else 3)
        base = base or wall
        rows.append({"what": f"100-case sweep, {backend}, {workers} worker(s)",
                     "value": wall, "unit": "s", "ratio": base / wall})
    single = _time(lambda: cditm.simulate(), repeat=20)
    rows.append({"what": "one default 30-s run", "value": 1e3 * single, "unit": "ms",
                 "ratio": None})
    per_second = None
    for t_end in (10.0, 100.0, 1000.0):
        wall = _time(lambda t=t_end: cditm.simulate(t_end=t), repeat=3)
        cost = 1e3 * wall / t_end
        per_second = per_second or cost
        rows.append({"what": f"run of {t_end:g} s: ms per simulated s", "value": cost,
                     "unit": "ms/s", "ratio": cost / per_second})
    rows.append({"what": "peak memory, one 1000-s run",
                 "value": _peak_mb(lambda: cditm.simulate(t_end=1000.0)), "unit": "MiB",
                 "ratio": None})
    rows.append({"what": "peak memory, 100-case sweep with series",
                 "value": _peak_mb(lambda: simulate_many(cases, workers=2)), "unit": "MiB",
                 "ratio": None})
    rows.append({"what": "peak memory, 100-case sweep metrics only",
                 "value": _peak_mb(lambda: simulate_many(cases, workers=2, keep_series=False)),
                 "unit": "MiB", "ratio": None})
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'what':<48}{'value':>12} {'unit':<6}{'ratio':>8}")
    for r in rows:
        ratio = "" if r["ratio"] is None else f"{r['ratio']:.2f}"
        print(f"{r['what']:<48}{r['value']:>12.3f} {r['unit']:<6}{ratio:>8}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
