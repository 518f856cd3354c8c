"""The tutorials: notebooks kept as text (jupytext percent format), executed and rendered.

``execute(path)`` runs one tutorial as a real notebook (jupytext reads it, nbclient runs it in
a fresh ``python3`` kernel started with this interpreter) and returns the executed notebook
with the CPU seconds its kernel used (user + system, imports and numba compilation included:
what the tutorial costs, whatever else the machine runs; the wall time is reported beside it);
``to_markdown`` renders it as a documentation page (code, printed output, figures), and the
executed ``.ipynb`` is offered for download beside it. The tests run ``execute`` too
(``tests/test_docs.py``), each tutorial within :data:`TIME_LIMIT_S`.
"""

from __future__ import annotations

import base64
import os
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TUTORIALS = ROOT / "docs" / "tutorials"
TIME_LIMIT_S = 60.0
#: a cell may wait this long (wall clock) on a loaded machine; the limit is on CPU time
CELL_TIMEOUT_S = 600
_CPU_CELL = ("import resource as _r\n"
             "print(sum(getattr(_r.getrusage(w), f) for w in (_r.RUSAGE_SELF, _r.RUSAGE_CHILDREN)"
             "\n          for f in ('ru_utime', 'ru_stime')))")


def tutorial_paths() -> list[Path]:
    """Every tutorial, in reading order (file names start with their number)."""
    return sorted(TUTORIALS.glob("[0-9]*.py"))


def execute(path: Path):
    """Run the tutorial at ``path`` in a new kernel; return ``(notebook, cpu_s, wall_s)``."""
    import jupytext
    import nbformat
    from nbclient import NotebookClient

    nb = jupytext.read(path)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells.append(nbformat.v4.new_code_cell(_CPU_CELL))
    with tempfile.TemporaryDirectory(prefix="cditm-tutorial-") as tmp:
        (Path(tmp) / "examples").symlink_to(ROOT / "examples")
        env_before = os.environ.get("MPLBACKEND")
        os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
        try:
            client = NotebookClient(nb, timeout=CELL_TIMEOUT_S, kernel_name="python3",
                                    resources={"metadata": {"path": tmp}})
            started = time.perf_counter()
            client.execute()
            wall = time.perf_counter() - started
        finally:
            if env_before is None:
                os.environ.pop("MPLBACKEND", None)
            else:
                os.environ["MPLBACKEND"] = env_before
    cpu = float(nb.cells.pop().outputs[0]["text"])
    return nb, cpu, wall


def title(nb) -> str:
    """The first heading of the notebook."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    raise ValueError("a tutorial starts with a '# Title' markdown cell")


def to_markdown(nb, stem: str, save) -> str:
    """The executed notebook as Markdown.

    ``save(name, content)`` stores a figure and returns its link from the page.
    """
    parts = []
    n = 0
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            parts.append(cell.source)
            continue
        if cell.cell_type != "code" or not cell.source.strip():
            continue
        parts.append(f"```python\n{cell.source}\n```")
        for out in cell.get("outputs", []):
            if out.output_type == "stream":
                parts.append(f"```text\n{out.text.rstrip()}\n```")
            elif out.output_type in ("execute_result", "display_data"):
                data = out.get("data", {})
                if "image/png" in data:
                    n += 1
                    link = save(f"{stem}-{n:02d}.png", base64.b64decode(data["image/png"]))
                    parts.append(f"![figure]({link})")
                elif "text/markdown" in data:
                    parts.append(data["text/markdown"])
                elif "text/plain" in data:
                    parts.append(f"```text\n{data['text/plain'].rstrip()}\n```")
            elif out.output_type == "error":
                raise RuntimeError(f"{stem}: {out.ename}: {out.evalue}")
    return "\n\n".join(parts) + "\n"
