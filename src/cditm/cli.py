"""Command line: ``cditm params | statics | simulate | seastates | size | sweep | paper |
compare | validate``. Only wires the library together.

Every error the program raises on purpose is printed as one line, ``cditm: error: ...``, with
exit code 2; a simulation that stops early exits with 3 after writing what it computed.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections.abc import Sequence
from typing import Any, NoReturn

from cditm import __version__
from cditm.config import PARAMS, Config, load_toml, parse_assignment
from cditm.errors import CditmError
from cditm.laws import law_names
from cditm.sea.options import add_sea_options, cmd_seastates, excitation_from_args
from cditm.settings import RunSettings, load_run_settings
from cditm.statics import TAGLINES, solve_statics

EXIT_ERROR = 2
EXIT_STOPPED = 3


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors are one line, like every other error."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_ERROR, f"cditm: error: {message} (see '{self.prog} --help')\n")


def _add_config_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", metavar="FILE.toml", help="TOML file of parameters")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="override a parameter (repeatable; see 'cditm params')")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="cditm", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"cditm {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("params", help="list every parameter with value, unit and meaning")
    _add_config_options(p)

    p = sub.add_parser("statics", help="static pre-tensions, thresholds and hoist tension")
    _add_config_options(p)

    p = sub.add_parser("simulate", help="simulate the crane with CDITM")
    _add_config_options(p)
    p.add_argument("--law", choices=law_names(), help="tension law (default damping)")
    p.add_argument("--t-end", type=float, metavar="S", help="duration [s] (default 30)")
    p.add_argument("--sample-dt", type=float, metavar="S", help="output interval [s] (0.01)")
    p.add_argument("--dt", type=float, metavar="S", help="RK4 step [s] (default: auto)")
    p.add_argument("--method", help="rk4 (default) or a SciPy method: DOP853, RK45, Radau")
    p.add_argument("--window-start", type=float, metavar="S",
                   help="start of the evaluation window [s] (default: one period)")
    p.add_argument("--out", action="append", default=[], metavar="FILE",
                   help="write the time series (.nc or .csv; repeatable)")
    p.add_argument("--plot", metavar="FILE.png", help="figure of swing and tensions")
    add_sea_options(p)

    p = sub.add_parser("seastates", help="the WMO sea-state code table (Hs, Tp)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")

    p = sub.add_parser("size", help="smallest F1s, delta1 keeping the swing in limits; winch duty")
    _add_config_options(p)
    p.add_argument("--law", default="winch",
                   choices=[n for n in law_names() if n.startswith("winch")],
                   help="winch law (default winch = winch-deadband)")
    p.add_argument("--roll-max", type=float, default=8.0, metavar="DEG",
                   help="largest roll amplitude [deg] (default 8; 0: no roll scenarios)")
    p.add_argument("--roll-step", type=float, default=2.0, metavar="DEG",
                   help="roll amplitude step [deg] (default 2)")
    p.add_argument("--pitch-max", type=float, default=0.0, metavar="DEG",
                   help="largest pitch amplitude [deg] (default 0: none)")
    p.add_argument("--pitch-step", type=float, default=2.0, metavar="DEG",
                   help="pitch amplitude step [deg] (default 2)")
    p.add_argument("--period", type=float, metavar="S", help="motion period [s] (config's)")
    p.add_argument("--psi-i-max", type=float, default=8.0, metavar="DEG",
                   help="allowed crane-frame |psi_i| [deg] (default 8)")
    p.add_argument("--psi-o-max", type=float, default=3.0, metavar="DEG",
                   help="allowed crane-frame |psi_o| [deg] (default 3)")
    p.add_argument("--f1s-min", type=float, default=5.0, metavar="N", help="(default 5)")
    p.add_argument("--f1s-max", type=float, default=60.0, metavar="N", help="(default 60)")
    p.add_argument("--delta-min", type=float, default=4.0, metavar="N", help="(default 4)")
    p.add_argument("--delta-max", type=float, default=24.0, metavar="N", help="(default 24)")
    p.add_argument("--delta-step", type=float, default=4.0, metavar="N", help="(default 4)")
    p.add_argument("--periods", type=float, default=3.0, metavar="N",
                   help="evaluated periods per run, after a first settling one (default 3)")

    p = sub.add_parser("sweep", help="sweep parameters: per-case metrics (CSV, NetCDF), figures")
    p.add_argument("specs", nargs="*", metavar="NAME=VALUES",
                   help="v1,v2,... or start:stop:step (inclusive); several give a grid")
    p.add_argument("--config", metavar="FILE.toml", help="TOML file of parameters")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="fix a parameter (repeatable)")
    p.add_argument("--law", choices=law_names(), help="tension law (default damping)")
    p.add_argument("--laws", metavar="A,B", help="several laws, one line each in the figures")
    p.add_argument("--t-end", type=float, metavar="S", help="duration [s] (default 30)")
    p.add_argument("--window-start", type=float, metavar="S",
                   help="start of the evaluation window [s] (default: one period)")
    _add_batch_options(p)
    p.add_argument("--out-dir", default="sweep", metavar="DIR",
                   help="folder of sweep.csv, sweep.nc and the figures (default ./sweep)")
    p.add_argument("--no-plot", action="store_true", help="no figures")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON")

    p = sub.add_parser("paper", help="reproduce the paper's Sections IV-V: figures and report")
    p.add_argument("--out", default="report", metavar="DIR", help="output folder (./report)")
    p.add_argument("--workers", type=int, metavar="N", help="worker threads (default: cores)")
    p.add_argument("--json", action="store_true", help="print the verdicts as JSON")

    p = sub.add_parser("compare", help="one scenario across laws: with vs without CDITM")
    _add_config_options(p)
    p.add_argument("--laws", default="none,constant,damping", metavar="A,B,...",
                   help="tension laws (default none,constant,damping; none is the baseline)")
    p.add_argument("--t-end", type=float, metavar="S", help="duration [s] (default 30)")
    p.add_argument("--plot", metavar="FILE.png", help="overlaid swing figure")
    p.add_argument("--plot-reduction", metavar="FILE.png", help="reduction bar figure")

    p = sub.add_parser("validate", help="a rig measurement against the simulation")
    _add_config_options(p)
    p.add_argument("--measured", required=True, metavar="FILE.csv",
                   help="columns t [s], psi_i [deg]; optional psi_o, T1, T2, T3")
    p.add_argument("--law", choices=law_names(), help="tension law (default damping)")
    p.add_argument("--window-start", type=float, metavar="S",
                   help="start of the evaluation window [s] (default: one period)")
    p.add_argument("--plot", metavar="FILE.png", help="overlay of measured and simulated")
    return parser


def _add_batch_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=int, metavar="N", help="parallel workers (default: cores)")
    p.add_argument("--scheduler", metavar="ADDR", help="Dask scheduler address (runs there)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar (default: when stderr is a terminal)")


def load_config(args: argparse.Namespace) -> Config:
    """Configuration from ``--config`` then ``--set`` overrides."""
    config = load_toml(args.config) if args.config else Config()
    changes = dict(parse_assignment(text) for text in args.overrides)
    return config.replace(**changes) if changes else config


def _print_json(data: Any) -> None:
    print(json.dumps(data, indent=2, allow_nan=False))


def cmd_params(args: argparse.Namespace) -> int:
    config = load_config(args)
    try:
        derived = solve_statics(config).as_dict()
    except CditmError:
        derived = {}
    rows = []
    for spec in PARAMS:
        value = getattr(config, spec.name)
        if value is None:
            value = derived.get(spec.name)
        rows.append({
            "name": spec.name, "value": value, "unit": spec.unit, "section": spec.section,
            "derived": getattr(config, spec.name) is None, "allowed": spec.allowed(),
            "meaning": spec.meaning,
        })
    if args.json:
        _print_json(rows)
        return 0
    nw = max(12, *(len(r["name"]) for r in rows))
    uw = max(7, *(len(r["unit"]) for r in rows))
    aw = max(22, *(len(r["allowed"]) for r in rows))
    print(f"{'name':<{nw}} {'value':>10} {'unit':<{uw}} {'allowed':<{aw}} meaning")
    for r in rows:
        value = "-" if r["value"] is None else f"{r['value']:.6g}"
        print(f"{r['name']:<{nw}} {value:>10} {r['unit']:<{uw}} {r['allowed']:<{aw}} "
              f"{r['meaning']}")
    return 0


def cmd_statics(args: argparse.Namespace) -> int:
    config = load_config(args)
    st = solve_statics(config)
    if args.json:
        out = st.as_dict() | {"derived": list(st.derived),
                              "tagline_lengths_m": st.lengths.tolist()}
        _print_json(out)
        return 0
    print("static equilibrium, hoist vertical, ship at rest (eq. 24 pre-tensions)")
    for k in range(3):
        f, d = f"F{k + 1}s", f"delta{k + 1}"
        lo, hi = st.F_s[k] - st.delta[k], st.F_s[k] + st.delta[k]
        print(f"  tagline {TAGLINES[k]:<4} {f} = {st.F_s[k]:9.4f} N{_derived_tag(f, st):<11} "
              f"{d} = {st.delta[k]:8.4f} N{_derived_tag(d, st):<11} band {lo:.4f}"
              f"-{hi:.4f} N  length {st.lengths[k]:.4f} m")
    print(f"  hoist tension = {st.hoist_tension:.4f} N "
          f"(payload weight {config.m_P * config.g:.4f} N)")
    return 0


def _derived_tag(name: str, statics: Any) -> str:
    return " (derived)" if name in statics.derived else ""


def _num(value: float | None) -> str:
    return f"{value:10.4f}" if value is not None else f"{'-':>10}"


def _format_summary(s: dict[str, Any], t_end: float) -> str:
    w0, w1 = s["window_s"]
    window = (f"evaluation window {w0:g}-{w1:g} s ({s['samples_in_window']} samples)"
              if s["samples_in_window"] else
              f"evaluation window: none (the run ended before t={w0:g} s)")
    lines = [
        f"cditm {__version__}: law {s['law']['law']}, {s['excitation'].get('label')}, "
        f"t_end {t_end:g} s",
        f"status: {s['status']} ({s['message']})",
        window,
        f"{'swing [deg]':<16}{'max':>10}{'min':>10}{'range':>10}{'rms':>10}",
    ]
    for name in ("psi_i", "psi_o", "psi_i_inertial", "psi_o_inertial"):
        m = s[name]
        lines.append(f"{name:<16}{_num(m['max'])}{_num(m['min'])}{_num(m['range'])}{_num(m['rms'])}")
    lines.append(f"{'tension [N]':<16}{'min':>10}{'max':>10}")
    for name, m in s["tension_N"].items():
        lines.append(f"{name:<16}{_num(m['min'])}{_num(m['max'])}")
    if "winch" in s:
        lines.append(f"{'winch':<8}{'band [N]':>16}{'outside [s]':>12}{'worst [N]':>10}"
                     f"{'|tau| [N m]':>12}{'|w| [rad/s]':>12}{'|P| [W]':>9}{'slack':>6}")
        for name, b in s["winch"]["band"].items():
            u = s["winch"]["duty"][name]
            n_slack = sum(1 for ev in s["winch"]["slack_events"] if ev["tagline"] == name)
            band = f"{b['band_N'][0]:.2f}-{b['band_N'][1]:.2f}"
            lines.append(f"{name:<8}{band:>16}{b['time_outside_s']:>12.3f}"
                         f"{b['worst_excursion_N']:>10.3f}{u['torque_Nm']['peak']:>12.3f}"
                         f"{u['speed_rad_s']['peak']:>12.3f}{u['power_W']['peak']:>9.3f}"
                         f"{n_slack:>6d}")
    for w in s["warnings"]:
        lines.append(f"warning: {w}")
    sol = s["solver"]
    detail = f"dt={sol['dt']:g} s, {sol['steps']} steps" if "dt" in sol else (
        f"rtol={sol['rtol']:g}, {sol['nfev']} evaluations")
    lines.append(f"solver: {sol['method']} {detail}, {1e3 * sol['wall_time_s']:.1f} ms")
    return "\n".join(lines)


def cmd_simulate(args: argparse.Namespace) -> int:
    from cditm.output import check_output_path, write_dataset
    from cditm.simulate import simulate

    config = load_config(args)
    run: RunSettings = load_run_settings(args.config).updated(
        law=args.law, t_end=args.t_end, sample_dt=args.sample_dt, dt=args.dt,
        method=args.method, window_start=args.window_start,
    )
    outs = [check_output_path(p) for p in args.out]
    if args.plot:
        from cditm.plotting import check_figure_path

        check_figure_path(args.plot)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = simulate(
            config, law=run.law, t_end=run.t_end, sample_dt=run.sample_dt, dt=run.dt,
            method=run.method, window_start=run.window_start,
            excitation=excitation_from_args(args),
        )
    for w in dict.fromkeys(str(c.message) for c in caught):
        print(f"cditm: warning: {w}", file=sys.stderr)
    if outs:
        ds = result.to_xarray()
        for path in outs:
            write_dataset(ds, path)
    if args.plot:
        from cditm.plotting import plot_swing

        plot_swing(result, args.plot)
    summary = result.summary()
    if args.json:
        _print_json(summary)
    else:
        print(_format_summary(summary, run.t_end))
    for w in summary["warnings"]:
        print(f"cditm: warning: {w}", file=sys.stderr)
    if not result.success:
        print(f"cditm: simulation {result.message}", file=sys.stderr)
        return EXIT_STOPPED
    return 0


def cmd_size(args: argparse.Namespace) -> int:
    from cditm.sizing import SizingSpec, format_report, size

    config = load_config(args)
    spec = SizingSpec(
        roll_max=args.roll_max, roll_step=args.roll_step, pitch_max=args.pitch_max,
        pitch_step=args.pitch_step, period=args.period, psi_i_max=args.psi_i_max,
        psi_o_max=args.psi_o_max, f1s_min=args.f1s_min, f1s_max=args.f1s_max,
        delta_min=args.delta_min, delta_max=args.delta_max, delta_step=args.delta_step,
        periods=args.periods, law=args.law,
    )
    rep = size(config, spec)
    if args.json:
        from cditm.results import _json_ready

        _print_json(_json_ready(rep))
    else:
        print(format_report(rep))
    if not rep["feasible"]:
        print(f"cditm: warning: {rep['message']}", file=sys.stderr)
    return 0



def _laws_list(text: str) -> list[str]:
    from cditm.config import unknown_name_message
    from cditm.errors import ConfigError

    laws = [w.strip() for w in text.split(",")]
    if not text.strip() or any(not w for w in laws):
        raise ConfigError(f"--laws {text!r}: give a comma-separated list of laws")
    for law in laws:
        if law not in law_names():
            raise ConfigError(unknown_name_message(law, law_names(), what="tension law"))
    if len(set(laws)) != len(laws):
        raise ConfigError(f"--laws {text!r}: a law is given twice")
    return laws


def cmd_sweep(args: argparse.Namespace) -> int:
    from pathlib import Path

    from cditm.errors import ConfigError
    from cditm.output import write_netcdf, write_table_csv
    from cditm.studies.sweep import metrics_table, parse_sweep, run_sweep, sweep_lines

    values = parse_sweep(args.specs)
    config = load_config(args)
    run = load_run_settings(args.config).updated(law=args.law, t_end=args.t_end,
                                                 window_start=args.window_start)
    laws = _laws_list(args.laws) if args.laws else None
    if laws and args.law:
        raise ConfigError("give either --law or --laws, not both")
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers {args.workers}: must be >= 1")
    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ds = run_sweep(values, config, laws=laws, law=run.law, t_end=run.t_end,
                   workers=args.workers, client=args.scheduler, progress=args.progress,
                   window_start=run.window_start)
    header, rows = metrics_table(ds)
    write_table_csv(out_dir / "sweep.csv", header, rows,
                    {"cditm_version": __version__, "swept": ds.attrs["swept"],
                     "laws": ds.attrs["laws"], "t_end_s": run.t_end,
                     "base_config": json.dumps(config.as_dict())})
    write_netcdf(ds, out_dir / "sweep.nc")
    figures = []
    if not args.no_plot:
        from cditm.plotting_studies import plot_sweep

        for name in values:
            xs, lines = sweep_lines(ds, name)
            unit = PARAMS_BY_NAME[name].unit
            figures.append(str(plot_sweep(xs, lines, out_dir / f"sweep_{name}.png",
                                          f"{name} [{unit}]", title=f"cditm sweep of {name}")))
    bad = int((ds["status"].values != 0).sum())
    if args.json:
        _print_json({"header": header, "rows": [[_jsonable(v) for v in r] for r in rows],
                     "files": [str(out_dir / "sweep.csv"), str(out_dir / "sweep.nc"), *figures]})
    else:
        print(f"cditm sweep: {len(rows)} cases ({', '.join(values)}), law(s) "
              f"{ds.attrs['laws']}, {run.t_end:g} s each, {ds.attrs['wall_time_s']:.2f} s wall")
        cols = [c for c in header if c in values or c == "law"] + [
            "psi_i_max", "psi_i_range", "psi_o_max", "psi_o_range", "status"]
        print("  ".join(f"{c:>12}" for c in cols))
        for r in rows:
            print("  ".join(f"{_cell(r[header.index(c)]):>12}" for c in cols))
        print(f"wrote {out_dir / 'sweep.csv'}, {out_dir / 'sweep.nc'}"
              + (f" and {len(figures)} figure(s)" if figures else ""))
    if bad:
        print(f"cditm: warning: {bad} case(s) did not finish; see 'message'", file=sys.stderr)
        return EXIT_STOPPED
    return 0


def _cell(v: Any) -> str:
    return f"{v:.4f}" if isinstance(v, float) else str(v)


def _jsonable(v: Any) -> Any:
    import math

    return None if isinstance(v, float) and not math.isfinite(v) else v


def cmd_paper(args: argparse.Namespace) -> int:
    import time

    from cditm.errors import ConfigError
    from cditm.studies.report import write_paper_report

    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers {args.workers}: must be >= 1")
    started = time.perf_counter()
    run, info = write_paper_report(args.out, workers=args.workers)
    verdicts = [{"figure": r.study.figure, "study": r.study.title, "verdict": r.verdict}
                for r in run.studies]
    verdicts += [{"figure": "Figs. 21-22", "study": "peak reduction > 76 %",
                  "verdict": run.reduction["verdict"]},
                 {"figure": "Figs. 21-22", "study": "swing period grows",
                  "verdict": run.period["verdict"]},
                 {"figure": "Figs. 19-20", "study": "tension II in 7.94-13.94 N",
                  "verdict": run.tension["verdict"]},
                 {"figure": "Figs. 23-24", "study": "sea states 4 and 6",
                  "verdict": run.sea.get("verdict", "not available in this build")}]
    if args.json:
        _print_json({"verdicts": verdicts, "stats": run.stats, **info})
        return 0
    for v in verdicts:
        print(f"{v['figure']:<12} {v['study']:<36} {v['verdict']}")
    print(f"{run.stats['cases']} cases, {run.stats['simulated_s']:g} s simulated, "
          f"{time.perf_counter() - started:.2f} s; report: {info['report'][0]}, "
          f"{info['report'][1]}")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from cditm.studies.compare import compare

    config = load_config(args)
    run = load_run_settings(args.config).updated(t_end=args.t_end)
    laws = _laws_list(args.laws)
    for opt in ("plot", "plot_reduction"):
        if getattr(args, opt):
            from cditm.plotting import check_figure_path

            check_figure_path(getattr(args, opt), f"--{opt.replace('_', '-')}")
    comp, rows = compare(config, laws, t_end=run.t_end, window_start=run.window_start)
    if args.plot:
        from cditm.plotting_studies import plot_comparison

        plot_comparison(comp.t, comp.series, args.plot, comp.window,
                        f"cditm compare: {', '.join(comp.metrics)}")
    if args.plot_reduction:
        from cditm.plotting_studies import plot_reduction

        plot_reduction(rows, args.plot_reduction, "reduction = 1 - with/without (law none)")
    if args.json:
        _print_json({"metrics": {law: {k: _jsonable(v) for k, v in m.items()}
                                 for law, m in comp.metrics.items()},
                     "reduction": rows, "window_s": list(comp.window)})
        return 0
    print(f"cditm compare: {comp.window[0]:g}-{comp.window[1]:g} s window, crane-frame psi_i "
          "[deg]; last column: the inertial range")
    print(f"{'law':<10}{'max':>9}{'min':>9}{'range':>9}{'rms':>9}{'range inertial':>16}")
    for law, m in comp.metrics.items():
        print(f"{law:<10}{m['psi_i_max']:9.3f}{m['psi_i_min']:9.3f}{m['psi_i_range']:9.3f}"
              f"{m['psi_i_rms']:9.3f}{m['psi_i_inertial_range']:16.3f}")
    print("reduction vs none (1 - with/without):")
    for row in rows:
        print(f"  {row['law']:<10}" + "  ".join(f"{k} {100 * v:6.1f} %" for k, v in row.items()
                                                if k != "law"))
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    from cditm.simulate import simulate
    from cditm.studies.rigdata import read_measured_csv
    from cditm.studies.validate import validate

    config = load_config(args)
    if args.plot:
        from cditm.plotting import check_figure_path

        check_figure_path(args.plot)
    measured = read_measured_csv(args.measured)
    run = load_run_settings(args.config).updated(law=args.law, window_start=args.window_start)
    t_end = float(measured["t"][-1])
    result = simulate(config, law=run.law, t_end=t_end, window_start=run.window_start
                      if run.window_start is None or run.window_start <= t_end else t_end)
    out = validate(measured, result)
    if args.plot:
        from cditm.plotting_studies import plot_validation

        lag = out["signals"]["psi_i"]["lag_s"]
        plot_validation(measured["t"], measured["psi_i"], result.t, result["psi_i"], args.plot,
                        lag, f"cditm validate: {args.measured}")
    if args.json:
        _print_json({"measured": args.measured, "law": run.law,
                     **{k: v for k, v in out.items()}} | {
            "signals": {n: {k: _jsonable(v) for k, v in m.items()}
                        for n, m in out["signals"].items()}})
        return 0
    w0, w1 = out["window_s"]
    print(f"cditm validate: {args.measured} against law {run.law}, window {w0:g}-{w1:g} s")
    print(f"{'signal':<8}{'mean |dev|':>12}{'/ range':>9}{'RMS err':>10}{'lag [s]':>9}"
          f"{'|dev| lag removed':>19}")
    for name, m in out["signals"].items():
        print(f"{name:<8}{m['mean_abs_deviation']:12.4f}{100 * m['ratio_to_measured_range']:8.1f}%"
              f"{m['rms_error']:10.4f}{m['lag_s']:9.3f}{m['mean_abs_deviation_lag_removed']:19.4f}")
    print("paper (Section V): 1.72 deg / 24.2 % at 8 deg roll, 0.32 deg / 10.9 % at 4 deg roll")
    return 0


PARAMS_BY_NAME = {p.name: p for p in PARAMS}

COMMANDS = {"params": cmd_params, "statics": cmd_statics, "simulate": cmd_simulate,
            "sweep": cmd_sweep, "paper": cmd_paper, "compare": cmd_compare,
            "validate": cmd_validate, "seastates": cmd_seastates, "size": cmd_size}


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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

