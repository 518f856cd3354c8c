"""Pieces every ``cditm`` sub-command shares: the parser class, options, config loading."""

from __future__ import annotations

import argparse
import json
from typing import Any, NoReturn

from cditm.config import Config, load_toml, parse_assignment

EXIT_OK = 0
EXIT_ERROR = 2
EXIT_STOPPED = 3
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors are one line, like every other error."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_ERROR, f"cditm: error: {message} (see '{self.prog} --help')\n")


def add_config_options(p: argparse.ArgumentParser) -> None:
    """``--config``, ``--set`` and ``--json``."""
    p.add_argument("--config", metavar="FILE.toml", help="TOML file of parameters")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="override a parameter (repeatable; see 'cditm params')")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")


def add_batch_options(p: argparse.ArgumentParser) -> None:
    """``--workers``, ``--scheduler`` and ``--progress`` of the batch commands."""
    p.add_argument("--workers", type=int, metavar="N", help="parallel workers (default: cores)")
    p.add_argument("--scheduler", metavar="ADDR", help="Dask scheduler address (runs there)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar (default: when stderr is a terminal)")


def input_files(args: argparse.Namespace) -> list[tuple[str, str | None]]:
    """``(option, path)`` of every input file the command was given (for
    :func:`cditm.output.check_distinct`: no output may be one of them)."""
    options = (("config", "--config"), ("motion", "--motion"), ("rao", "--rao"),
               ("measured", "--measured"))
    return [(opt, getattr(args, attr, None)) for attr, opt in options]


def load_config(args: argparse.Namespace) -> Config:
    """Configuration from ``--config`` then ``--set`` overrides."""
    config = load_toml(args.config) if args.config else Config()
    changes = dict(parse_assignment(text) for text in args.overrides)
    return config.replace(**changes) if changes else config


def print_json(data: Any) -> None:
    """Print ``data`` as indented, strict JSON (NaN and infinities become null)."""
    from cditm.results import json_ready

    print(json.dumps(json_ready(data), indent=2, allow_nan=False))


def num(value: float | None) -> str:
    """A number in a 10-wide column, or a dash."""
    return f"{value:10.4f}" if value is not None else f"{'-':>10}"
