"""The ``cditm`` console script: the command of :func:`cditm.cli.main`, and Ctrl-C at any time.

Importing :mod:`cditm` takes most of a second (NumPy, numba, xarray). This module lives
outside the package so that the import itself runs inside a ``try``: Ctrl-C while it loads
prints ``cditm: interrupted`` and exits with 130, as it does later, never a traceback.
"""

import sys

EXIT_INTERRUPTED = 130


def main() -> int:
    """Run ``cditm`` with the command-line arguments; the exit code."""
    try:
        from cditm.cli import main as cli_main

        return cli_main()
    except KeyboardInterrupt:
        print("cditm: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
