"""Command-line options for sea states and recorded motion (the physics lives in cditm.sea)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from cditm.errors import ConfigError
from cditm.sea.states import REPRESENTATIVE_SOURCE, SEA_STATES, WMO_SOURCE


def add_sea_options(p: argparse.ArgumentParser) -> None:
    """Add the irregular-sea and recorded-motion options to ``cditm simulate``."""
    g = p.add_argument_group("irregular sea / recorded motion (default: regular motion)")
    g.add_argument("--sea-state", type=int, metavar="N", help="WMO sea-state code 0-9")
    g.add_argument("--seed", type=int, metavar="S", help="seed of the random phases")
    g.add_argument("--hs", type=float, metavar="M", help="significant wave height [m]")
    g.add_argument("--tp", type=float, metavar="S", help="peak period [s]")
    g.add_argument("--spectrum", choices=("jonswap", "pm"), help="wave spectrum (jonswap)")
    g.add_argument("--gamma", type=float, help="JONSWAP peak enhancement (default DNV rule)")
    g.add_argument("--heading", type=float, metavar="DEG",
                   help="wave heading to the bow [deg]: 0 following, 90 beam (default), 180 head")
    g.add_argument("--froude-scale", type=float, metavar="LAMBDA",
                   help="full-scale/model length ratio: a full-scale sea drives the lab rig")
    g.add_argument("--rao", metavar="FILE.csv", help="vessel RAO table (default: parametric)")
    g.add_argument("--components", type=int, metavar="N", help="harmonic components (200)")
    g.add_argument("--motion", metavar="FILE.csv", help="replay a recorded ship motion")


def excitation_from_args(args: argparse.Namespace) -> Any | None:
    """The excitation the options ask for, or None for the configuration's regular motion."""
    sea = [n for n in ("sea_state", "seed", "hs", "tp", "spectrum", "gamma", "heading",
                       "froude_scale", "rao", "components") if getattr(args, n) is not None]
    if args.motion is not None:
        if sea:
            raise ConfigError(f"--motion replays a record; it cannot be combined with "
                              f"--{sea[0].replace('_', '-')}")
        from cditm.sea.recorded import RecordedMotion

        return RecordedMotion.from_csv(args.motion)
    if not sea:
        return None
    if args.sea_state is None and (args.hs is None or args.tp is None):
        given = next(n for n in sea if n not in ("sea_state",))
        raise ConfigError(f"--{given.replace('_', '-')} needs an irregular sea: give "
                          f"--sea-state N (or --hs M with --tp S) and --seed S")
    if args.seed is None:
        raise ConfigError("an irregular sea needs --seed S (an integer >= 0) to be reproducible")
    from cditm.sea.irregular import IrregularMotion, SeaSpec
    from cditm.sea.vessel import read_rao_csv

    kwargs = {"seed": args.seed, "hs": args.hs, "tp": args.tp, "sea_state": args.sea_state,
              "gamma": args.gamma, "heading": args.heading}
    if args.spectrum is not None:
        kwargs["spectrum"] = args.spectrum
    if args.froude_scale is not None:
        kwargs["froude_scale"] = args.froude_scale
    if args.components is not None:
        kwargs["n_components"] = args.components
    vessel = read_rao_csv(args.rao) if args.rao else None
    return IrregularMotion.from_sea(SeaSpec(**kwargs), vessel)


def cmd_seastates(args: argparse.Namespace) -> int:
    """Print the WMO sea-state code table."""
    rows = [s.as_dict() for s in SEA_STATES]
    if args.json:
        out = {"source_codes": WMO_SOURCE, "source_representative": REPRESENTATIVE_SOURCE,
               "sea_states": rows}
        print(json.dumps(out, indent=2, allow_nan=False))
        return 0
    print(f"{'code':<5}{'description':<19}{'Hs range [m]':<14}{'Hs [m]':>8}{'Tp [s]':>8}")
    for s in SEA_STATES:
        hi = "" if s.hs_max == float("inf") else f"{s.hs_max:g}"
        rng = f"> {s.hs_min:g}" if not hi else f"{s.hs_min:g}-{hi}"
        print(f"{s.code:<5}{s.description:<19}{rng:<14}{_opt(s.hs):>8}{_opt(s.tp):>8}")
    print(f"codes and ranges: {WMO_SOURCE}")
    print(f"Hs, Tp: {REPRESENTATIVE_SOURCE}")
    return 0


def _opt(value: float | None) -> str:
    return "-" if value is None else f"{value:g}"
