"""A configuration and its run settings as a TOML file that ``cditm simulate --config`` reads.

Floats are written with ``repr`` (the shortest text that reads back to the same double), so a
design written here reads back bit for bit. Parameters left to the statics (``F2s``, ...
when ``None``) are left out, as they are in a hand-written file.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from cditm.config import PARAMS, SECTIONS, Config
from cditm.errors import ConfigError


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        f = float(v)
        if not math.isfinite(f):
            raise ConfigError(f"cannot write the non-finite value {v!r} to TOML")
        return repr(f)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise ConfigError(f"cannot write {v!r} to TOML")


def config_toml(config: Config, run: dict[str, Any] | None = None,
                comments: list[str] | None = None) -> str:
    """TOML text of ``config`` (sections as in ``examples/table1.toml``) and ``[run]``."""
    lines = [f"# {c}" if c else "#" for c in (comments or [])]
    for section in SECTIONS:
        entries = [(p.name, getattr(config, p.name)) for p in PARAMS if p.section == section]
        entries = [(n, v) for n, v in entries if v is not None]
        if not entries:
            continue
        lines += ["", f"[{section}]"] + [f"{n} = {_value(v)}" for n, v in entries]
    mech = config.mechanism.as_dict()
    if mech != {"kind": "cditm"}:
        lines += ["", "[mechanism]"]
        lines += [f"{k} = {_value(v)}" for k, v in mech.items() if k != "tagline"]
        for t in mech.get("tagline", []):
            lines += ["", "[[mechanism.tagline]]"]
            lines += [f"{k} = {_value(v)}" for k, v in t.items()]
    if run:
        lines += ["", "[run]"]
        lines += [f"{k} = {_value(v)}" for k, v in run.items() if v is not None]
    return "\n".join(lines).lstrip("\n") + "\n"


def write_config_toml(path: str | Path, config: Config, run: dict[str, Any] | None = None,
                      comments: list[str] | None = None) -> Path:
    """Write :func:`config_toml` to ``path`` atomically; check it reads back unchanged."""
    from cditm.config import load_toml
    from cditm.output import atomic_path

    path = Path(path)
    text = config_toml(config, run, comments)
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
        if load_toml(tmp) != config:  # pragma: no cover - a writer bug, never silent
            raise ConfigError(f"{path}: the written configuration does not read back equal")
    return path
