"""Sweeping the sea: ``cditm sweep seed=1,2,3 hs=2,3 --sea-state 4``.

The sea values ``seed``, ``hs`` [m], ``tp`` [s] and ``heading`` [deg] can be swept like the
model parameters. Each combination gets its own irregular excitation (its own random phases
for its seed), built from the sea settings (``[sea]`` and the options) with the swept values
applied, and the swept values label the cases (coordinates of the sweep's result).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

from cditm.errors import ConfigError

SWEEPABLE: dict[str, str] = {"seed": "", "hs": "m", "tp": "s", "heading": "deg"}
"""Sweepable sea values and their units."""


def split_specs(specs: Sequence[str]) -> tuple[list[str], dict[str, list[float | int]]]:
    """Separate the sea specifications (``seed=...``, ``hs=...``) from the model's.

    Returns the other specifications unchanged and ``{name: values}`` of the sea ones, parsed
    like any sweep (``v1,v2`` or ``start:stop:step``) and checked: seeds integers >= 0, ``hs``
    and ``tp`` > 0, ``heading`` finite.
    """
    from cditm.studies.sweep import parse_values

    rest: list[str] = []
    sea: dict[str, list[float | int]] = {}
    for spec in specs:
        name, sep, text = spec.partition("=")
        name = name.strip()
        if not sep or name not in SWEEPABLE:
            rest.append(spec)
            continue
        if name in sea:
            raise ConfigError(f"sweep: {name} is given twice")
        values = parse_values(name, text)
        checked: list[float | int] = []
        for v in values:
            if name == "seed":
                if not (float(v).is_integer() and v >= 0):
                    raise ConfigError(f"sweep seed={v:g} is out of range; allowed: integers "
                                      f">= 0")
                checked.append(int(v))
            elif name in ("hs", "tp") and not v > 0:
                raise ConfigError(f"sweep {name}={v:g} {SWEEPABLE[name]} is out of range; "
                                  f"allowed: > 0 {SWEEPABLE[name]}")
            else:
                checked.append(float(v))
        sea[name] = checked
    return rest, sea


def sea_cases(cases: Sequence[Any], values: dict[str, Sequence[float | int]],
              settings: Any) -> tuple[list[Any], float]:
    """Every case of ``cases`` in every combination of the sea ``values``.

    Parameters
    ----------
    cases : sequence of cditm.batch.Case
        The model cases (parameters and laws).
    values : dict
        Swept sea values (:func:`split_specs`).
    settings : cditm.sea.settings.SeaSettings
        The sea the swept values modify (sea state, spectrum, RAO file, ...).

    Returns
    -------
    cases : list of Case
        With their own excitation and the sea values added to their labels.
    settled : float
        The latest end of a start-up ramp over the excitations [s] (the default start of
        the evaluation window, common to all cases).
    """
    from cditm.batch import Case
    from cditm.sea.settings import SeaSettings, build_excitation

    settings = settings or SeaSettings()
    names = list(values)
    excitations = []
    for combo in itertools.product(*(values[n] for n in names)):
        labels = dict(zip(names, combo, strict=True))
        where = ", ".join(f"{k}={v:g}" for k, v in labels.items())
        try:
            exc = build_excitation(settings.updated(**labels))
        except ConfigError as exc_:
            raise ConfigError(f"sweep {where}: {exc_}") from None
        excitations.append((labels, exc))
    out = [Case(c.config, c.law, exc, {**c.labels, **labels})
           for c in cases for labels, exc in excitations]
    settled = max((getattr(e, "settled", 0.0) or 0.0) for _, e in excitations)
    return out, float(settled) if math.isfinite(settled) else 0.0
