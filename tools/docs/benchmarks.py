"""The benchmark table of the performance page: measure (``main``) and render (``render``).

``python tools/docs/benchmarks.py`` runs every benchmark of ``benchmarks/run_all.py --quick
--json`` (all but the engine comparison, which needs the ``bench`` extra: MuJoCo), each script
with run_all's own arguments (:data:`run_all.SCRIPTS`) in its own process as run_all does, and
writes ``docs/data/benchmarks.json``: the results as run_all prints them, with the command, the
commit and the machine they come from. A benchmark that fails is recorded as failed, with the
end of its error output, instead of losing the others' results. The docs build renders that
file (it does not rerun the benchmarks: they take many minutes, and timings on a shared machine
are only comparable within one run); ``tests/test_docs.py`` checks that its keys are run_all's.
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
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import run_all

    results: dict[str, Any] = {}
    failed: dict[str, str] = {}
    for name, cmd in run_all.SCRIPTS.items():
        if name == "engines":  # --quick
            continue
        argv = [sys.executable, str(ROOT / "benchmarks" / cmd[0]), *cmd[1:], "--json"]
        print(f"== {name}: {' '.join(cmd)}", flush=True)
        out = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True)
        if out.returncode == 0:
            results[name] = json.loads(out.stdout)
        else:
            failed[name] = f"exit {out.returncode}: " + out.stderr.strip()[-600:]
            print(f"   failed: {failed[name]}", flush=True)
    doc = {
        "command": "python tools/docs/benchmarks.py: each script of python "
                   + " ".join(COMMAND) + ", one process each, with its arguments",
        "commit": _git("rev-parse", "HEAD"),
        "code_modified": dirty,
        "date": started.strftime("%Y-%m-%d %H:%M UTC"),
        "machine": {"python": platform.python_version(), "platform": platform.platform(),
                    "cpus": os.cpu_count(), "load_average_1min": os.getloadavg()[0]},
        "results": results,
        "failed": failed,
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
    for name, why in doc.get("failed", {}).items():
        out.append(f"### `{name}`\n\n**This benchmark failed** in the measured run:\n\n"
                   f"```text\n{why}\n```\n")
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
