"""cditm against SciPy and MuJoCo on one default 30-s run, at equal accuracy.

The case: Table 1 (``cditm.Config()``), eq. 24 damping law (pre-tensions and bands from
``cditm.solve_statics``), roll 6 deg sin(2 pi t / 6), pitch 0, 30 s, output every 0.01 s, the
payload plumb below the jib tip and moving with it at t = 0.

Accuracy is the largest absolute difference of the crane-frame swing psi_i and psi_o [deg] on
the output grid from a tight reference, ``cditm.simulate(config, dt=0.000625)`` (checked, unless
``--no-cartesian``, against the independent Cartesian DOP853 model of
tests/reference_cartesian.py). For each engine the settings are tried from the cheapest up and
the first that comes within ``--tol`` (0.01 deg) is kept, and the kept settings are timed in
``--repeat`` interleaved rounds (each engine once per round, cditm five times), so that load
from other processes falls on all of them alike; best and median are reported:

- ``cditm``: ``cditm.simulate(..., dt=...)``, compiled fixed-step RK4; dt divides 0.01 s;
- ``scipy RK45`` / ``scipy DOP853``: ``solve_ivp`` with the NumPy right-hand side of
  benchmarks/engines_scipy.py (what a careful user writes), over ``rtol`` (atol = 1e-3 rtol);
- ``mujoco xfrc loop``: benchmarks/engines_mujoco.py, ship on kinematic hinges set every step,
  hoist a ball joint with a rigid massless link, eq. 24 in Python every step into
  ``xfrc_applied`` between ``mj_step1`` and ``mj_step2`` (semi-implicit Euler), over the timestep;
- ``mujoco native``: the same bodies with the taglines as tendon actuators (eq. 24 as an affine
  bias with force clamping) and the ship roll as a stiff harmonic oscillator, so MuJoCo's own
  RK4 runs with no Python in the step loop: the best MuJoCo can do on this system.

Times are wall-clock of one complete run (setup of the run, integration, crane-frame swing),
warm (numba kernels loaded, MuJoCo model compiled once beforehand); ratios are to cditm's time
measured in the same process. Usage::

    python benchmarks/bench_engines.py [--repeat N] [--tol DEG] [--no-cartesian] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import engines_mujoco  # noqa: E402
import engines_scipy  # noqa: E402

REFERENCE_DT = 0.000625
CDITM_DTS = (0.01, 0.005, 0.0025, 0.002, 0.00125, 0.001)
SCIPY_RTOLS = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7, 1e-8)
MUJOCO_LOOP_STEPS = (0.01, 0.005, 0.0025, 0.002, 0.001, 0.0005)
MUJOCO_NATIVE_STEPS = (0.01, 0.005, 0.0025, 0.002, 0.001, 0.0005)
CDITM_RUNS_PER_ROUND = 5


def case_from_config(config, statics) -> engines_scipy.Case:
    """Plain numbers of the case for the self-contained engines."""
    pts = engines_scipy.crane_points(
        config.rad("theta2y"), config.rad("beta1"), config.rad("beta2"), config.L_O2D,
        config.L_O2E, config.L_EF, config.L_O2H, config.L_HM, config.L_MN)
    return engines_scipy.Case(
        L=config.L_PD, m=config.m_P, g=config.g, points=pts,
        P2=np.array([config.Lx, config.Ly, config.Lz]), slew=config.rad("theta2z"),
        F_s=np.asarray(statics.F_s, dtype=float), delta=np.asarray(statics.delta, dtype=float),
        c_damp=config.c_damp, pitch_amp=config.rad("theta1x_amp"),
        roll_amp=config.rad("theta1y_amp"), period=config.period)


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def _error(ref, psi_i, psi_o) -> float:
    ri, ro = ref
    if len(psi_i) != len(ri):
        return math.inf
    e = max(np.max(np.abs(np.asarray(psi_i) - ri)), np.max(np.abs(np.asarray(psi_o) - ro)))
    return float(e) if np.isfinite(e) else math.inf


class Engine:
    """One engine: a ladder of settings (cheapest first) and how to run one of them."""

    def __init__(self, name, setting_name, settings, make, note=""):
        self.name = name
        self.setting_name = setting_name
        self.settings = settings
        self.make = make  # setting -> zero-argument callable returning (psi_i, psi_o, work)
        self.note = note
        self.last_swing = None  # swing of the chosen setting (psi_i, psi_o) [deg]

    def scan(self, ref, tol):
        """Try the settings cheapest first; keep the first within ``tol`` (or the best)."""
        rows = []
        self.run = None
        self.last_swing = None
        for s in self.settings:
            run = self.make(s)
            run()  # warm (first call of a new setting: model build, caches)
            sec, (pi, po, work) = _timed(run)
            err = _error(ref, pi, po)
            rows.append({"setting": s, "error_deg": err, "time_ms": 1e3 * sec, "work": work})
            if err <= tol:
                self.run = run
                self.last_swing = (np.asarray(pi), np.asarray(po))
                break
        self.times = []
        pick = rows[-1] if self.run is not None else min(rows, key=lambda r: r["error_deg"])
        return {"engine": self.name, "setting_name": self.setting_name,
                "reached": self.run is not None, "setting": pick["setting"],
                "error_deg": pick["error_deg"], "work": pick["work"], "scan": rows,
                "note": self.note, "best_ms": pick["time_ms"], "median_ms": pick["time_ms"],
                "timed_runs": 1}

    def time_once(self, n: int = 1) -> None:
        for _ in range(n):
            self.times.append(_timed(self.run)[0])

    def finish(self, row) -> None:
        if self.times:
            row.update(best_ms=1e3 * min(self.times),
                       median_ms=1e3 * statistics.median(self.times),
                       timed_runs=len(self.times))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15,
                    help="timing rounds of the chosen settings (cditm runs 5x per round)")
    ap.add_argument("--tol", type=float, default=0.01, help="accuracy to reach [deg]")
    ap.add_argument("--no-cartesian", action="store_true",
                    help="skip the ~10 s cross-check of the reference")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    import scipy

    import cditm

    config = cditm.Config()
    statics = cditm.solve_statics(config)
    case = case_from_config(config, statics)
    t_end, dt_out = 30.0, 0.01

    cditm.simulate(config, law="damping", t_end=t_end)  # loads (or compiles) the kernels
    ref_sec, ref_res = _timed(
        lambda: cditm.simulate(config, law="damping", t_end=t_end, dt=REFERENCE_DT))
    ref = (np.asarray(ref_res["psi_i"]), np.asarray(ref_res["psi_o"]))
    reference = {"what": f"cditm.simulate(dt={REFERENCE_DT})", "time_ms": 1e3 * ref_sec,
                 "swing_range_deg": [float(ref[0].min()), float(ref[0].max())]}
    cartesian = None
    if not args.no_cartesian:
        cartesian = _cartesian_check(ref)

    engines = []

    def cditm_run(dt):
        def run():
            r = cditm.simulate(config, law="damping", t_end=t_end, dt=dt)
            return r["psi_i"], r["psi_o"], f"{r.solver['steps']} steps"
        return run

    engines.append(Engine("cditm", "dt [s]", CDITM_DTS, cditm_run,
                          "compiled fixed-step RK4 (cditm.simulate)"))

    for method in ("RK45", "DOP853"):
        def scipy_run(rtol, method=method):
            def run():
                _, pi, po, nfev = engines_scipy.simulate(case, t_end, dt_out, method, rtol)
                return pi, po, f"{nfev} fev"
            return run
        engines.append(Engine(f"scipy {method}", "rtol", SCIPY_RTOLS, scipy_run,
                              "solve_ivp, NumPy RHS, atol = 1e-3 rtol"))

    if engines_mujoco.available():
        def loop_run(h):
            model = engines_mujoco.MujocoModel(case, h, "Euler")

            def run():
                _, pi, po = model.run(t_end, dt_out)
                return pi, po, f"{round(t_end / h)} steps"
            return run

        def native_run(h, integrator):
            model = engines_mujoco.NativeMujocoModel(case, h, integrator)

            def run():
                _, pi, po = model.run(t_end, dt_out)
                return pi, po, f"{round(t_end / h)} {integrator} steps"
            return run

        engines.append(Engine("mujoco xfrc loop", "timestep [s]", MUJOCO_LOOP_STEPS, loop_run,
                              "Euler; eq. 24 in Python each step -> xfrc_applied"))
        for integrator in ("Euler", "RK4"):
            engines.append(Engine(
                f"mujoco native {integrator}", "timestep [s]", MUJOCO_NATIVE_STEPS,
                lambda h, integrator=integrator: native_run(h, integrator),
                f"{integrator}; tendon actuators, oscillator base, mj_step(nstep)"))

    rows = []
    for eng in engines:
        row = eng.scan(ref, args.tol)
        if cartesian is not None and eng.last_swing is not None:
            row["error_vs_cartesian_deg"] = _error(cartesian["swing"], *eng.last_swing)
        rows.append(row)
    # Timing in rounds, every engine once per round (cditm, being fast, several times), so
    # that load from other processes falls on all engines alike.
    timed = [e for e in engines if e.run is not None]
    for _ in range(args.repeat):
        for eng in timed:
            eng.time_once(CDITM_RUNS_PER_ROUND if eng.name == "cditm" else 1)
    for eng, row in zip(engines, rows, strict=True):
        eng.finish(row)
    if not engines_mujoco.available():
        for name in ("mujoco xfrc loop", "mujoco native Euler", "mujoco native RK4"):
            rows.append({"engine": name, "missing": "mujoco not installed"})

    base = rows[0]
    for r in rows:
        if "best_ms" in r:
            r["x_cditm_best"] = r["best_ms"] / base["best_ms"]
            r["x_cditm_median"] = r["median_ms"] / base["median_ms"]

    summary = {}
    for family in ("scipy", "mujoco"):
        ok = [r for r in rows if r["engine"].startswith(family) and r.get("reached")]
        if ok:
            fastest = min(ok, key=lambda r: r["best_ms"])
            summary[family] = {"engine": fastest["engine"], "setting": fastest["setting"],
                               "best_ms": fastest["best_ms"],
                               "x_cditm_best": fastest["x_cditm_best"],
                               "x_cditm_median": fastest["x_cditm_median"]}
        elif family == "mujoco" and not engines_mujoco.available():
            summary[family] = "mujoco not installed"
        else:
            summary[family] = f"no {family} setting reached {args.tol:g} deg"

    out = {
        "case": "Table 1, law damping, roll 6 deg sin(2 pi t/6), pitch 0, 30 s, output 0.01 s",
        "tol_deg": args.tol,
        "reference": reference,
        "cartesian_check": None if cartesian is None else
        {k: v for k, v in cartesian.items() if k != "swing"},
        "engines": rows,
        "summary": summary,
        "versions": {"python": platform.python_version(), "numpy": np.__version__,
                     "scipy": scipy.__version__, "cditm": cditm.__version__,
                     "mujoco": engines_mujoco.version() or "not installed"},
        "machine": {"processor": platform.machine(), "cores": _cores()},
    }
    if args.json:
        print(json.dumps(out, indent=2, default=float))
    else:
        _print_table(out)
    return 0


def _cores() -> int:
    import os
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


def _cartesian_check(ref):
    """The reference against tests/reference_cartesian.py (independent Cartesian DOP853)."""
    tests = HERE.parent / "tests"
    if not (tests / "reference_cartesian.py").exists():
        return None
    sys.path.insert(0, str(tests))
    try:
        from reference_cartesian import reference_solve
    finally:
        sys.path.remove(str(tests))
    sec, cart = _timed(reference_solve)
    err = _error(ref, cart["psi_i"], cart["psi_o"])
    return {"what": "tests/reference_cartesian.py reference_solve (DOP853, rtol 1e-11)",
            "time_ms": 1e3 * sec, "reference_vs_cartesian_deg": err,
            "swing": (np.asarray(cart["psi_i"]), np.asarray(cart["psi_o"]))}


def _fmt_setting(v) -> str:
    return f"{v:g}"


def _print_table(out) -> None:
    ref = out["reference"]
    print(f"Case: {out['case']}")
    print(f"Accuracy: max |d psi_i|, |d psi_o| on the output grid vs {ref['what']} "
          f"(swing {ref['swing_range_deg'][0]:.3f} .. {ref['swing_range_deg'][1]:.3f} deg); "
          f"target {out['tol_deg']:g} deg")
    cc = out["cartesian_check"]
    if cc:
        print(f"Reference vs independent Cartesian model: {cc['reference_vs_cartesian_deg']:.2e} "
              f"deg (engines' errors against it: column 'vs cart.')")
    head = (f"{'engine':<20}{'setting':<20}{'error [deg]':>12}{'best [ms]':>11}"
            f"{'median [ms]':>13}{'x cditm':>9}{'vs cart.':>10}  work")
    print()
    print(head)
    print("-" * len(head))
    for r in out["engines"]:
        if "missing" in r:
            print(f"{r['engine']:<20}{r['missing']}")
            continue
        setting = f"{r['setting_name'].split()[0]} = {_fmt_setting(r['setting'])}"
        vc = f"{r['error_vs_cartesian_deg']:.1e}" if "error_vs_cartesian_deg" in r else "-"
        flag = "" if r["reached"] else "  (target NOT reached: best of the scan)"
        print(f"{r['engine']:<20}{setting:<20}{r['error_deg']:>12.2e}{r['best_ms']:>11.2f}"
              f"{r['median_ms']:>13.2f}{r['x_cditm_best']:>9.1f}{vc:>10}  {r['work']}{flag}")
    print()
    cd = out["engines"][0]
    print(f"At equal accuracy (<= {out['tol_deg']:g} deg), cditm {cd['best_ms']:.2f} ms:")
    for family, v in out["summary"].items():
        if isinstance(v, str):
            print(f"  fastest {family:<7} {v}")
        else:
            print(f"  fastest {family:<7} {v['engine']} ({v['best_ms']:.2f} ms) = "
                  f"{v['x_cditm_best']:.1f}x cditm (median ratio {v['x_cditm_median']:.1f}x)")
    print()
    print("Scan (one warm run per setting, cheapest first, stops at the first within target):")
    for r in out["engines"]:
        if "scan" not in r:
            continue
        cells = ", ".join(f"{_fmt_setting(s['setting'])}: {s['error_deg']:.1e} deg "
                          f"{s['time_ms']:.1f} ms" for s in r["scan"])
        print(f"  {r['engine']:<19} {r['setting_name']:<13} {cells}")
    v = out["versions"]
    print()
    print(f"python {v['python']}, numpy {v['numpy']}, scipy {v['scipy']}, cditm {v['cditm']}, "
          f"mujoco {v['mujoco']}; {out['machine']['cores']} cores")


if __name__ == "__main__":
    raise SystemExit(main())
