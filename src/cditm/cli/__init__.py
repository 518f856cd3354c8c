"""Command line: ``cditm params | statics | simulate | seastates | size | sweep | paper |
compare | validate``. Only wires the library together.

Every error the program raises on purpose is printed as one line, ``cditm: error: ...``, with
exit code 2; a simulation that stops early exits with 3 after writing what it computed. Each
module of this package adds its sub-commands (``register``) and maps them to functions
(``COMMANDS``): :mod:`~cditm.cli.run` (one configuration), :mod:`~cditm.cli.design` (sizing),
:mod:`~cditm.cli.studies` (sweeps, the paper, comparisons, validation).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from cditm import __version__
from cditm.cli import design, linear, operations, run, studies
from cditm.cli.common import EXIT_ERROR, EXIT_STOPPED, Parser
from cditm.errors import CditmError

MODULES = (run, design, studies, linear, operations)
COMMANDS = {name: fn for m in MODULES for name, fn in m.COMMANDS.items()}

__all__ = ["COMMANDS", "EXIT_ERROR", "EXIT_STOPPED", "build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The ``cditm`` argument parser with every sub-command."""
    parser = Parser(prog="cditm", description="Simulate and design an offshore crane with a "
                    "Cable-Driven Inverted Tetrahedron Mechanism (CDITM).")
    parser.add_argument("--version", action="version", version=f"cditm {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in MODULES:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``cditm`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except CditmError as exc:
        print(f"cditm: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("cditm: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `cditm params | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:  # a file that could not be written or read
        where = f" {exc.filename}" if exc.filename else ""
        print(f"cditm: error: cannot access{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
