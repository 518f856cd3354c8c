"""Every benchmark in one command: tables one after another, or one JSON document.

Usage: ``python benchmarks/run_all.py [--json] [--quick]``. ``--quick`` skips the slow
engine comparison against SciPy and MuJoCo (about 20 s). Each script runs in its own process so
that one's memory and threads do not disturb another's timings.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCRIPTS = {
    "core": ["bench_core.py"],
    "batch": ["bench_batch.py", "--dask"],
    "engines": ["bench_engines.py", "--no-cartesian"],
    "winch": ["bench_winch.py"],
    "irregular": ["bench_irregular.py"],
    "linear": ["bench_linear.py"],
    "optimize": ["bench_optimize.py"],
    "memory": ["bench_memory.py", "--quick"],  # the 1e6-s streamed run: bench_memory.py alone
    "paper": ["bench_paper.py"],
    "operability": ["bench_operability.py", "--quick"],  # the 1200-case grid: run it alone
}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--quick", action="store_true", help="skip the engine comparison")
    args = ap.parse_args()
    results = {}
    for name, cmd in SCRIPTS.items():
        if args.quick and name == "engines":
            continue
        argv = [sys.executable, str(HERE / cmd[0]), *cmd[1:]]
        if args.json:
            out = subprocess.run([*argv, "--json"], check=True, capture_output=True, text=True)
            results[name] = json.loads(out.stdout)
        else:
            print(f"== {name}: {' '.join(cmd)}", flush=True)
            subprocess.run(argv, check=True)
            print(flush=True)
    if args.json:
        print(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
