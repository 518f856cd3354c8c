"""Speed of one default simulation (Table 1, damping law, 6 deg roll, 30 s).

Prints a table (or JSON with --json): warm wall time of ``cditm.simulate`` and where it goes
(base-motion sampling, compiled RK4 loop, observations, result assembly), and the wall time of
``cditm simulate`` in a fresh process (import, cached compile, run). Ratios are measured in the
same run. Usage: ``python benchmarks/bench_core.py [--repeat N] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import time

from timing import best_and_median


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    import numpy as np

    import cditm
    from cditm.laws import make_law
    from cditm.simulate import build_problem
    from cditm.solvers import rk4

    config = cditm.Config()
    cditm.simulate(config)  # warm-up (loads or compiles the kernels)
    rows = {}
    rows["simulate (default 30 s)"] = best_and_median(lambda: cditm.simulate(config), args.repeat)

    excitation = cditm.RegularMotion.from_config(config)
    problem, _ = build_problem(config, make_law("damping", config), excitation, 30.0, 0.01)
    times = np.arange(2 * 3000 + 1) * 0.005
    rows["  base-motion sampling"] = best_and_median(lambda: problem.base_rows(times), args.repeat)
    base = problem.base_rows(times)
    states = np.empty((3001, 4))

    def kernel() -> None:
        y = problem.y0.copy()
        rk4._rk4_chunk(y, base, 0.01, 3000, 1, problem.params, problem.code, states, 1,
                       problem.psi_o_limit)

    rows["  compiled RK4 loop"] = best_and_median(kernel, args.repeat)
    rows["  solve_rk4 total"] = best_and_median(lambda: rk4.solve_rk4(problem), args.repeat)
    result = cditm.simulate(config)
    rows["to_xarray"] = best_and_median(result.to_xarray, args.repeat)

    exe = shutil.which("cditm") or f"{sys.executable} -m cditm"
    fresh = []
    for _ in range(3):
        t0 = time.perf_counter()
        subprocess.run([*exe.split(), "simulate", "--json"], check=True,
                       capture_output=True)
        fresh.append(time.perf_counter() - t0)
    rows["fresh process: cditm simulate"] = (min(fresh), statistics.median(fresh))

    out = {name: {"best_ms": 1e3 * b, "median_ms": 1e3 * m} for name, (b, m) in rows.items()}
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f"{'what':<34}{'best [ms]':>12}{'median [ms]':>14}")
        for name, v in out.items():
            print(f"{name:<34}{v['best_ms']:>12.2f}{v['median_ms']:>14.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
