"""The result of a simulation: sampled variables, their units, metadata and a summary.

Variables are stored at the edge units they are written in (degrees for angles), under the
names used in NetCDF and CSV output. :meth:`SimulationResult.to_xarray` gives an
``xarray.Dataset`` with units in the attributes and the full configuration and package version
in the global attributes.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cditm import metrics
from cditm.config import Config
from cditm.statics import TAGLINES, Statics

# name: (unit, description)
VARIABLES: dict[str, tuple[str, str]] = {
    "psi_i": ("deg", "in-plane swing, crane frame (eq. 1; what a jib encoder measures)"),
    "psi_o": ("deg", "out-of-plane swing, crane frame (eq. 1)"),
    "psi_i_inertial": ("deg", "in-plane swing against the true vertical (eq. 13)"),
    "psi_o_inertial": ("deg", "out-of-plane swing against the true vertical (eq. 13)"),
    "T1": ("N", "tension of tagline I (P to F)"),
    "T2": ("N", "tension of tagline II (P to N)"),
    "T3": ("N", "tension of tagline III (P to S)"),
    "hoist_tension": ("N", "tension of the hoist cable PD"),
    "x_P": ("m", "payload position x0, inertial frame (eq. 6)"),
    "y_P": ("m", "payload position y0, inertial frame (eq. 7)"),
    "z_P": ("m", "payload position z0, inertial frame (eq. 8)"),
    "L_PF": ("m", "length of tagline I (eq. 9)"),
    "L_PN": ("m", "length of tagline II"),
    "L_PS": ("m", "length of tagline III"),
    "theta1x": ("deg", "ship pitch"),
    "theta1y": ("deg", "ship roll"),
    # written only when the excitation has them (irregular or recorded motion):
    "theta1z": ("deg", "ship yaw"),
    "sway": ("m", "ship origin translation along x0"),
    "surge": ("m", "ship origin translation along y0 (the ship's long axis at zero yaw)"),
    "heave": ("m", "ship origin translation along z0 (up)"),
}
SWING = ("psi_i", "psi_o", "psi_i_inertial", "psi_o_inertial")
MIN_WINDOW_SAMPLES = 10
TENSIONS = ("T1", "T2", "T3")


def package_version() -> str:
    """Installed version of cditm."""
    from cditm import __version__

    return __version__


@dataclass(frozen=True)
class SimulationResult:
    """Sampled response of one simulation.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Output times [s].
    data : dict of str to ndarray
        Variables of :data:`VARIABLES` (and any a law adds), each shape (n,), edge units.
    units : dict of str to (str, str)
        Unit and description of each variable.
    config : Config
        The configuration simulated.
    law : dict
        Tension law description.
    excitation : dict
        Ship motion description (includes the seed of a random one).
    statics : Statics or None
        Pre-tensions used (``None`` without taglines).
    status : int
        0 finished, otherwise stopped early (see ``message``).
    message : str
        What happened.
    solver : dict
        Integration method and settings.
    window : tuple of float
        Evaluation window ``(start, end)`` [s] of the summary metrics.
    tension_demand : ndarray, shape (n, 3)
        Tensions the law asked for before clamping at zero [N] (negative: the tagline would
        have had to push).
    states : ndarray, shape (n, n_state)
        Raw solver state at ``t``: inertial swing [rad], its rates [rad/s], law states (SI).
    law_report : dict
        What a law with states reports (winch laws: band adherence, winch duty and slack
        events, :func:`cditm.winch.winch_report`); empty for the ideal laws.
    """

    t: np.ndarray
    data: dict[str, np.ndarray]
    units: dict[str, tuple[str, str]]
    config: Config
    law: dict[str, Any]
    excitation: dict[str, Any]
    statics: Statics | None
    status: int
    message: str
    solver: dict[str, Any]
    window: tuple[float, float]
    tension_demand: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    law_report: dict[str, Any] = field(default_factory=dict, repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "t":
            return self.t
        return self.data[name]

    @property
    def success(self) -> bool:
        """Whether the run reached ``t_end``."""
        return self.status == 0

    def window_warnings(self, samples: int) -> list[str]:
        """A line when the evaluation window holds too few samples for its metrics to mean much.

        Fewer than :data:`MIN_WINDOW_SAMPLES` samples, or a window shorter than one excitation
        period when the excitation has one.
        """
        w0, w1 = self.window
        period = self.excitation.get("period_s")
        short = isinstance(period, (int, float)) and w1 - w0 < period
        if samples >= MIN_WINDOW_SAMPLES and not short:
            return []
        return [f"the evaluation window {w0:g}-{w1:g} s holds {samples} sample(s)"
                + (f", less than one {period:g}-s excitation period" if short else "")
                + ": its metrics mean little (lengthen t_end or move window_start)"]

    def tension_warnings(self) -> list[str]:
        """Lines on tensions the model cannot deliver: never silent.

        Pre-tensions set by hand that do not balance the payload at rest; a hoist that would
        have to push; one line per tagline whose law demanded a negative (pushing) tension, or,
        for the winch laws, per tagline that went slack (from the interpolated slack events).
        """
        lines = []
        balance = self.statics.balance_warning() if self.statics is not None else None
        if balance:
            lines.append(balance)
        hoist = self.data["hoist_tension"]
        if hoist.size and hoist.min() < 0.0:
            k = int(np.argmin(hoist))
            first = float(self.t[np.argmax(hoist < 0.0)])
            lines.append(
                f"hoist cable: the motion needs a pushing hoist from t={first:.3g} s (tension "
                f"down to {hoist[k]:.4g} N at t={self.t[k]:.3g} s); an inextensible cable "
                f"cannot push, so the results from then on are not physical"
            )
        if self.law_report:
            from cditm.winch import slack_warnings

            return lines + slack_warnings(self.law_report)
        for k in range(3):
            spans = metrics.intervals(self.t, self.tension_demand[:, k] < 0.0)
            if spans:
                total = metrics.time_where(self.t, self.tension_demand[:, k] < 0.0)
                first = spans[0]
                lines.append(
                    f"tagline {TAGLINES[k]}: the law asked for a negative tension (a push) "
                    f"during {total:.3g} s in {len(spans)} interval(s), first at "
                    f"t={first[0]:.3g}-{first[1]:.3g} s; the tension was held at 0 (slack)"
                )
        return lines

    def summary(self) -> dict[str, Any]:
        """Metrics over the evaluation window, with status and settings (JSON-ready)."""
        mask = metrics.window_mask(self.t, *self.window)
        out: dict[str, Any] = {
            "status": "finished" if self.success else "stopped",
            "message": self.message,
            "law": self.law,
            "excitation": self.excitation,
            "window_s": list(self.window),
            "samples_in_window": int(mask.sum()),
        }
        for name in SWING:
            out[name] = metrics.signal_metrics(self.data[name][mask])
            out[name]["unit"] = "deg"
        out["tension_N"] = {
            name: metrics.extremes(self.data[name][mask]) for name in (*TENSIONS, "hoist_tension")
        }
        if self.statics is not None:
            out["statics_N"] = self.statics.as_dict()
        if self.law_report:
            out["winch"] = self.law_report
        out["warnings"] = self.window_warnings(int(mask.sum())) + self.tension_warnings()
        out["solver"] = self.solver
        return json_ready(out)

    def attributes(self) -> dict[str, str | float | int]:
        """Global attributes written to every output file."""
        return {
            "title": "cditm simulation of an offshore crane with a CDITM",
            "cditm_version": package_version(),
            "config": json.dumps(self.config.as_dict()),
            "law": json.dumps(self.law),
            "excitation": json.dumps(self.excitation),
            "statics": json.dumps(self.statics.as_dict() if self.statics else None),
            "solver": json.dumps(self.solver),
            "status": self.status,
            "message": self.message,
            "window_start_s": self.window[0],
            "window_end_s": self.window[1],
            "seed": str(self.excitation.get("seed", "none")),
        }

    def to_xarray(self) -> Any:
        """The result as an ``xarray.Dataset`` (dimension ``t``; units in attributes)."""
        import xarray as xr

        variables = {
            name: ("t", values, {"units": self.units[name][0], "long_name": self.units[name][1]})
            for name, values in self.data.items()
        }
        ds = xr.Dataset(
            variables,
            coords={"t": ("t", self.t, {"units": "s", "long_name": "time"})},
            attrs=self.attributes(),
        )
        return ds


def json_ready(value: Any) -> Any:
    """Replace non-finite floats by ``None`` and NumPy scalars by Python ones."""
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, (np.floating, float)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value
