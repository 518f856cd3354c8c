"""The ``cditm`` console script: the command of :func:`cditm.cli.main`, and Ctrl-C at any time.

Importing :mod:`cditm` takes most of a second (NumPy, numba, xarray). This module lives
outside the package so that the import itself runs inside a ``try``: Ctrl-C while it loads
prints ``cditm: interrupted`` and exits with 130, as it does later, never a traceback.

A signal that arrives while C code runs is acted on by the next Python code, and while numba
compiles or loads its cache that is often a ``ctypes`` callback of llvmlite. Python cannot let
an exception leave a callback: it prints "Exception ignored ..." with a traceback and goes on,
and the Ctrl-C would be lost. :func:`redeliver_interrupts` catches those and raises the same
interrupt again in the main thread a moment later, where the command's clean-up handles it.
Once the command has returned, Ctrl-C and SIGTERM no longer change its outcome. SIGTERM
while cditm loads, before the command's own handler exists, is answered as later:
``cditm: terminated`` and 143 (nothing has been written yet).
"""

import os
import signal
import sys
import threading

EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143
REDELIVERY_DELAY = 0.01  # [s] long enough for the callback to return to C first
#: Thread pools of the BLAS libraries NumPy and SciPy may use. cditm runs its cases in parallel
#: itself (threads, processes, Dask) and draws figures in processes, on matrices of a dozen
#: rows: BLAS threads only oversubscribe the cores and spin (``cditm paper`` spent 0.75 s of
#: its 10 s of CPU in OpenBLAS's thread server). Dask's nanny sets the same for its workers.
#: Set before NumPy loads; a value the user set is kept.
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS",
                         "VECLIB_MAXIMUM_THREADS")


class TerminatedWhileLoading(BaseException):
    """SIGTERM before :mod:`cditm.cli` installed its handler (raised by :func:`_on_sigterm`)."""


def _on_sigterm(signum, frame) -> None:
    raise TerminatedWhileLoading(signum)


def _raise_in_main(exc_type: type) -> None:
    import ctypes

    ident = threading.main_thread().ident
    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(ident), ctypes.py_object(exc_type))


def redeliver_interrupts(unraisable) -> None:
    """A :data:`sys.unraisablehook`: an interrupt nothing could raise is raised again, later.

    ``KeyboardInterrupt`` and ``cditm``'s ``Terminated`` (SIGTERM) are raised in the main
    thread after ``REDELIVERY_DELAY``; everything else goes to Python's own hook.
    """
    exc_type = unraisable.exc_type
    errors = sys.modules.get("cditm.errors")
    interrupts: tuple[type, ...] = (KeyboardInterrupt, TerminatedWhileLoading)
    if errors is not None:
        interrupts += (errors.Terminated,)
    if isinstance(exc_type, type) and issubclass(exc_type, interrupts):
        threading.Timer(REDELIVERY_DELAY, _raise_in_main, args=(exc_type,)).start()
        return
    sys.__unraisablehook__(unraisable)


def main() -> int:
    """Run ``cditm`` with the command-line arguments; the exit code."""
    sys.unraisablehook = redeliver_interrupts
    for name in BLAS_THREAD_VARIABLES:
        os.environ.setdefault(name, "1")
    previous = signal.signal(signal.SIGTERM, _on_sigterm)  # until the command sets its own
    try:
        from cditm.cli import main as cli_main

        code = cli_main()
    except KeyboardInterrupt:
        print("cditm: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except TerminatedWhileLoading:
        print("cditm: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL if previous is None else previous)
    # the command is done and its files are written; Python's tear-down of numba's compiled
    # code takes a few tenths of a second, in which Ctrl-C or SIGTERM would kill the process
    # (-SIGINT, -SIGTERM, with no word) and turn a finished command into a failed one
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
