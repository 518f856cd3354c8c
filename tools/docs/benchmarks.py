"""The benchmark table of the performance page: measure (``main``) and render (``render``).

``python tools/docs/benchmarks.py`` runs ``python benchmarks/run_all.py --quick --json`` (every
benchmark but the engine comparison, which needs the ``bench`` extra: MuJoCo) and writes
``docs/data/benchmarks.json``: the results as run_all prints them, with the command, the commit
and the machine they come from. The docs build renders that file (it does not rerun the
benchmarks: they take minutes, and timings on a shared machine are only comparable within one
run); ``tests/test_docs.py`` checks that its keys are run_all's.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "docs" / "data" / "benchmarks.json"
COMMAND = ["benchmarks/run_all.py", "--quick", "--json"]


def _git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                          check=True).stdout.strip()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DATA)
    args = ap.parse_args()
    dirty = bool(_git("status", "--porcelain", "--untracked-files=no", "--", "src",
                      "benchmarks"))
    started = datetime.datetime.now(datetime.UTC)
    out = subprocess.run([sys.executable, *COMMAND], cwd=ROOT, check=True, capture_output=True,
                         text=True)
    doc = {
        "command": "python " + " ".join(COMMAND),
        "commit": _git("rev-parse", "HEAD"),
        "code_modified": dirty,
        "date": started.strftime("%Y-%m-%d %H:%M UTC"),
        "machine": {"python": platform.python_version(), "platform": platform.platform(),
                    "cpus": os.cpu_count(), "load_average_1min": os.getloadavg()[0]},
        "results": json.loads(out.stdout),
    }
    args.out.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0


def _fmt(v: Any) -> str:
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, int):
        return f"{v:,}".replace(",", " ")
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _flat(prefix: str, value: Any, rows: list[tuple[str, Any]]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _flat(f"{prefix} / {k}" if prefix else str(k), v, rows)
    else:
        rows.append((prefix, value))


def _table(value: Any) -> list[str]:
    if isinstance(value, list) and value and all(isinstance(r, dict) for r in value):
        cols = list(dict.fromkeys(k for r in value for k in r))
        lines = ["| " + " | ".join(cols) + " |", "|" + " --- |" * len(cols)]
        lines += ["| " + " | ".join(_fmt(r.get(c, "")) for c in cols) + " |" for r in value]
        return lines
    if isinstance(value, dict):
        # dicts of records with the same keys: one row each
        items = list(value.items())
        if items and all(isinstance(v, dict) and not any(isinstance(x, dict) for x in v.values())
                         for _, v in items):
            return _table([{"": k, **v} for k, v in items])
    rows: list[tuple[str, Any]] = []
    _flat("", value, rows)
    return ["| measure | value |", "| --- | --- |"] + [f"| {k} | {_fmt(v)} |" for k, v in rows]


def render(doc: dict[str, Any]) -> str:
    """Markdown: one section per benchmark; its scalars in one table, each group in its own."""
    out = []
    for name, value in doc["results"].items():
        out.append(f"### `{name}`\n")
        if not isinstance(value, dict):
            out += [*_table(value), ""]
            continue
        scalars = {k: v for k, v in value.items() if not isinstance(v, (dict, list))}
        if scalars:
            out += [*_table(scalars), ""]
        for part, sub in value.items():
            if isinstance(sub, (dict, list)):
                out += [f"**{part}**\n", *_table(sub), ""]
    return "\n".join(out)


if __name__ == "__main__":
    sys.exit(main())
