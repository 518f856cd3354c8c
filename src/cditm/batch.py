"""Many simulations in one call: threads or processes on this machine, or a Dask cluster.

:func:`simulate_many` runs a list of :class:`Case` (or plain configurations) and returns one
``xarray.Dataset`` with a ``case`` dimension: the varied parameters as coordinates, the summary
metrics of every case, and (unless ``keep_series=False``) the time series on ``(case, t)``.
Each case runs exactly the code of :func:`cditm.simulate`, so a batch gives bit-for-bit the
results of single runs. A case that raises is recorded with its parameters and message; the
other cases are kept. An interrupted batch (Ctrl-C) returns what finished, marked.

Backends
--------
``threads`` (default)
    The compiled kernels release the GIL, so threads use every core without start-up cost.
``processes``
    A local process pool (``concurrent.futures``), for laws or excitations that hold the GIL.
``dask``
    ``client=`` a ``distributed.Client`` or a scheduler address; without one, a local cluster
    of processes is started for the call. Needs the ``dask`` extra.
"""

from __future__ import annotations

import itertools
import os
import re
import sys
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cditm.config import SPECS, Config, unknown_name_message
from cditm.errors import CditmError, ConfigError, SimulationError
from cditm.excitation import Excitation
from cditm.laws import law_names
from cditm.results import SWING
from cditm.sea.sweep import SWEEPABLE as SEA_UNITS
from cditm.simulate import simulate

BACKENDS = ("threads", "processes", "dask")
STATUS_ERROR = -1
STATUS_NOT_RUN = -2


@dataclass(frozen=True)
class Case:
    """One simulation of a batch.

    Attributes
    ----------
    config : Config
        Model parameters.
    law : str or None
        Tension law; ``None`` takes the batch's ``law``.
    excitation : Excitation or None
        Ship motion; ``None`` takes the batch's (default: the config's regular motion).
    labels : dict
        Varied values that identify the case (coordinates of the ``case`` dimension).
    """

    config: Config
    law: str | None = None
    excitation: Excitation | None = None
    labels: dict[str, Any] = field(default_factory=dict)


def grid(base: Config | None = None, laws: Sequence[str] | None = None,
         **values: Sequence[float]) -> list[Case]:
    """Cases on the Cartesian product of parameter ``values`` (and of ``laws`` if given).

    >>> cases = grid(theta1y_amp=[4, 6, 8], laws=["none", "damping"])  # 6 cases
    """
    base = base or Config()
    for name, seq in values.items():
        if name not in SPECS:
            raise ConfigError(unknown_name_message(name, SPECS))
        if isinstance(seq, (str, bytes)) or len(seq) == 0:
            raise ConfigError(f"sweep of {name}: give a non-empty list of values")
    law_list: list[str | None] = list(laws) if laws else [None]
    for law in law_list:
        if law is not None and law not in law_names():
            raise ConfigError(unknown_name_message(law, law_names(), what="tension law"))
    names = list(values)
    cases = []
    for law in law_list:
        for combo in itertools.product(*(values[n] for n in names)):
            labels = dict(zip(names, combo, strict=True))
            config = base.replace(**labels)
            if laws:
                labels = {"law": law, **labels}
            cases.append(Case(config, law, None, labels))
    return cases


@dataclass(frozen=True)
class _Outcome:
    index: int
    status: int
    message: str
    metrics: dict[str, float]
    series: dict[str, np.ndarray] | None
    t: np.ndarray | None
    units: dict[str, tuple[str, str]] | None = None


def run_case(index: int, case: Case, options: dict[str, Any],
             keep_series: bool = True) -> _Outcome:
    """Run one case; any error becomes a recorded outcome naming the case's parameters."""
    opts = {k: v for k, v in options.items() if k not in ("law", "excitation")}
    law = case.law or options["law"]
    excitation = case.excitation or options["excitation"]
    try:
        result = simulate(case.config, law=law, excitation=excitation, **opts)
    except Exception as exc:
        where = ", ".join(f"{k}={v}" for k, v in case.labels.items()) or f"case {index}"
        kind = "" if isinstance(exc, CditmError) else f"{type(exc).__name__}: "
        return _Outcome(index, STATUS_ERROR, f"{where}: {kind}{exc}", {}, None, None)
    series = dict(result.data) if keep_series else None
    return _Outcome(index, result.status, result.message, result.metrics().row(), series,
                    result.t if keep_series else None,
                    {n: result.units[n] for n in result.data} if keep_series else None)


def require_complete(ds: Any, what: str) -> None:
    """Raise if a batch was interrupted, or if one of its cases failed with an error.

    For studies whose conclusions need every case (the paper report, a comparison): an
    interrupted batch re-raises ``KeyboardInterrupt``; a failed case raises a
    :class:`~cditm.errors.SimulationError` carrying that case's message.
    """
    if ds.attrs.get("interrupted"):
        raise KeyboardInterrupt
    failed = np.flatnonzero(ds["status"].values == STATUS_ERROR)
    if failed.size:
        raise SimulationError(f"{what}: {ds['message'].values[failed[0]]}")


def _coerce(cases: Iterable[Case | Config]) -> list[Case]:
    out = []
    for c in cases:
        if isinstance(c, Config):
            out.append(Case(c))
        elif isinstance(c, Case):
            out.append(c)
        else:
            raise ConfigError(f"batch entry {c!r} is neither a Case nor a Config")
    if not out:
        raise ConfigError("the batch is empty: give at least one case")
    return out


def _progress(total: int, enabled: bool | None) -> Any:
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="case", file=sys.stderr, dynamic_ncols=True)


def _executor(backend: str, workers: int, client: Any) -> tuple[Executor, Any]:
    """An executor for ``backend`` and whatever must be closed after it."""
    if backend == "threads":
        from concurrent.futures import ThreadPoolExecutor

        return ThreadPoolExecutor(max_workers=workers), None
    if backend == "processes":
        from concurrent.futures import ProcessPoolExecutor

        return ProcessPoolExecutor(max_workers=workers), None
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ConfigError(
            "backend 'dask' needs the dask extra: pip install 'cditm[dask]'"
        ) from None
    owned = None
    if client is None:
        import logging

        owned = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                             dashboard_address=None, silence_logs=logging.ERROR)
        client = Client(owned)
    elif isinstance(client, str):
        from cditm.scheduler import check_scheduler_address

        address = check_scheduler_address(client)
        try:
            client = owned = Client(address)
        except Exception as exc:  # no scheduler there, refused, timed out, bad TLS...
            first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
            raise ConfigError(f"cannot connect to the Dask scheduler {address!r}: {first}"
                              ) from None
    return client.get_executor(), owned


def simulate_many(
    cases: Iterable[Case | Config],
    *,
    law: str = "damping",
    t_end: float = 30.0,
    excitation: Excitation | None = None,
    sample_dt: float = 0.01,
    dt: float | None = None,
    method: str = "rk4",
    window_start: float | None = None,
    backend: str = "threads",
    workers: int | None = None,
    client: Any = None,
    progress: bool | None = None,
    keep_series: bool = True,
) -> Any:
    """Simulate every case and gather the results in one ``xarray.Dataset``.

    Parameters
    ----------
    cases : iterable of Case or Config
        What to run (see :func:`grid`).
    law, t_end, excitation, sample_dt, dt, method, window_start
        As in :func:`cditm.simulate`, for every case that does not set its own law/excitation.
    backend : {"threads", "processes", "dask"}
        Where to run (module docstring). Given ``client``, the backend is ``dask``.
    workers : int, optional
        Parallel workers (default: the machine's cores).
    client : distributed.Client or str, optional
        Dask client or scheduler address.
    progress : bool, optional
        Progress bar on stderr; default only when stderr is a terminal.
    keep_series : bool
        Keep the time series (``False``: metrics only, memory independent of ``t_end``).

    Returns
    -------
    xarray.Dataset
        Dimension ``case`` (and ``t`` with the series): per-case metrics ``psi_i_max``,
        ``psi_i_range``, ..., ``T2_min``, ``status``, ``message``; varied parameters as
        coordinates.
    """
    items = _coerce(cases)
    if client is not None:
        backend = "dask"
    if backend not in BACKENDS:
        raise ConfigError(f"backend={backend!r} is not one of {', '.join(BACKENDS)}")
    if workers is None:
        workers = os.cpu_count() or 1
    if not (isinstance(workers, int) and workers >= 1):
        raise ConfigError(f"workers={workers!r} must be a positive integer")
    options = {"law": law, "t_end": t_end, "excitation": excitation, "sample_dt": sample_dt,
               "dt": dt, "method": method, "window_start": window_start}
    started = time.perf_counter()
    outcomes: list[_Outcome | None] = [None] * len(items)
    bar = _progress(len(items), progress)
    interrupted = False
    if workers == 1 and backend == "threads":
        try:
            for i, case in enumerate(items):
                outcomes[i] = run_case(i, case, options, keep_series)
                if bar is not None:
                    bar.update(1)
        except KeyboardInterrupt:
            interrupted = True
    else:
        executor, owned = _executor(backend, workers, client)
        pending: set[Future] = set()
        try:
            pending = {executor.submit(run_case, i, c, options, keep_series)
                       for i, c in enumerate(items)}
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    out = fut.result()
                    outcomes[out.index] = out
                    if bar is not None:
                        bar.update(1)
                done = set()  # release finished futures (a Dask cluster frees their memory)
        except KeyboardInterrupt:
            interrupted = True
            for fut in pending:
                fut.cancel()
        finally:
            if backend == "dask":
                executor.shutdown(wait=not interrupted)
            else:
                executor.shutdown(wait=not interrupted, cancel_futures=True)
            if owned is not None:
                owned.close()
    if bar is not None:
        bar.close()
    return _gather(items, outcomes, options, keep_series,
                   {"backend": backend, "workers": workers,
                    "wall_time_s": time.perf_counter() - started,
                    "interrupted": int(interrupted)})


def _gather(items: list[Case], outcomes: list[_Outcome | None], options: dict[str, Any],
            keep_series: bool, info: dict[str, Any]) -> Any:
    import json

    import xarray as xr

    from cditm.results import package_version

    n = len(items)
    done = [o for o in outcomes if o is not None]
    # the union over cases, in first-seen order: a law's extra metrics appear even when the
    # first case ran another law
    # (the fixed swing and tension columns always exist, even when every case failed)
    fixed = [f"{s}_{k}" for s in SWING for k in ("max", "min", "range", "rms")]
    fixed += [f"hoist_tension_{k}" for k in ("min", "max")]
    metric_names = list(dict.fromkeys([*fixed, *(k for o in done for k in o.metrics)]))
    data: dict[str, Any] = {}
    for name in metric_names:
        values = np.full(n, np.nan)
        for o in done:
            values[o.index] = o.metrics.get(name, np.nan)
        data[name] = ("case", values, {"units": _metric_unit(name)})
    status = np.full(n, STATUS_NOT_RUN, dtype=np.int64)
    message = np.array(["not run (batch interrupted)"] * n, dtype=object)
    for o in done:
        status[o.index], message[o.index] = o.status, o.message
    data["status"] = ("case", status, {"meaning": "0 finished, >0 stopped early, "
                                                  "-1 error, -2 not run"})
    data["message"] = ("case", message.astype(str))
    coords: dict[str, Any] = {"case": np.arange(n)}
    label_names = list(dict.fromkeys(k for c in items for k in c.labels))
    for name in label_names:
        values = [c.labels.get(name) for c in items]
        unit = SPECS[name].unit if name in SPECS else SEA_UNITS.get(name, "")
        coords[name] = ("case", np.array(values), {"units": unit})
    if keep_series and any(o.series for o in done):
        t_full = max((o.t for o in done if o.t is not None), key=len)
        # the union of series over cases: a batch of several laws keeps each law's own series
        series_names = dict.fromkeys(k for o in done if o.series for k in o.series)
        units = {k: v for o in done if o.units for k, v in o.units.items()}
        for name in series_names:
            block = np.full((n, t_full.size), np.nan)
            for o in done:
                if o.series is not None and name in o.series:
                    block[o.index, :o.series[name].size] = o.series[name]
            unit, long_name = units.get(name, ("", name))
            data[name] = (("case", "t"), block, {"units": unit, "long_name": long_name})
        coords["t"] = ("t", t_full, {"units": "s"})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({
        "title": "cditm batch of simulations",
        "cditm_version": package_version(),
        "options": json.dumps({k: v for k, v in options.items() if k != "excitation"}),
        "first_config": json.dumps(items[0].config.as_dict()),
        **info,
    })
    return ds


def _metric_unit(name: str) -> str:
    if name.startswith("psi"):
        return "deg"
    if name == "wall_time_s":
        return "s"
    if name == "tension_demand_min":
        return "N"
    if re.match(r"T\d+_", name) or name.startswith("hoist"):
        return "N"
    return ""
