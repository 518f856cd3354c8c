"""Where the time of ``cditm paper`` goes: total, simulation and figures, warm.

Runs ``cditm paper --out TMP`` in a fresh process once to warm numba's cache, then
``--repeat`` more times (default 3), and prints per run: the process's wall time (start-up and
imports included), the report's own total, simulation and figure times (its "Wall time" line)
and the CPU time the process and its children used (on a shared machine CPU time moves less
than wall time). The summary row is the minimum of each column. ``--json`` prints the rows and
the summary as JSON.

Usage: ``python benchmarks/bench_paper.py [--repeat N] [--workers N] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

WALL = re.compile(r"Wall time: simulation ([\d.]+) s, figures ([\d.]+) s, total ([\d.]+) s")


def _children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run_once(workers: int | None) -> dict[str, float]:
    """One ``cditm paper`` in a fresh process: wall, CPU and the report's own times [s]."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "report"
        argv = [sys.executable, "-m", "cditm", "paper", "--out", str(out)]
        if workers:
            argv += ["--workers", str(workers)]
        cpu0, t0 = _children_cpu(), time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True, text=True)
        wall, cpu = time.perf_counter() - t0, _children_cpu() - cpu0
        m = WALL.search((out / "report.md").read_text(encoding="utf-8"))
        if m is None:
            raise RuntimeError("report.md has no 'Wall time' line")
        sim, fig, total = (float(v) for v in m.groups())
    return {"process_s": wall, "total_s": total, "simulation_s": sim, "figures_s": fig,
            "cpu_s": cpu}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="timed runs after the warm-up")
    ap.add_argument("--workers", type=int, help="cditm paper --workers (default: cores)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    run_once(args.workers)  # warm numba's cache and the OS file cache
    rows = [run_once(args.workers) for _ in range(max(1, args.repeat))]
    best = {k: min(r[k] for r in rows) for k in rows[0]}
    if args.json:
        print(json.dumps({"runs": rows, "min": best}, indent=2))
        return 0
    cols = list(rows[0])
    print(f"{'run':<6}" + "".join(f"{c:>14}" for c in cols))
    for i, r in enumerate(rows, 1):
        print(f"{i:<6}" + "".join(f"{r[c]:>14.2f}" for c in cols))
    print(f"{'min':<6}" + "".join(f"{best[c]:>14.2f}" for c in cols))
    return 0


if __name__ == "__main__":
    sys.exit(main())
