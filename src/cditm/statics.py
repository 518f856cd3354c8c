"""Static pre-tensions of the taglines (eq. 24's F_is; model.md section 5).

With the ship at rest and the hoist cable vertical, the horizontal components of the three
tagline forces must cancel. Given ``F1s``, this fixes ``F2s`` and ``F3s`` (a 2 x 2 linear
system); the thresholds follow by the same ratio, ``delta_k = delta1 F_ks / F1s``. The hoist
carries the rest of the weight. Values set explicitly in the configuration are kept as given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cditm.config import Config
from cditm.errors import StaticsError
from cditm.frames import crane_geometry

TAGLINES = ("I", "II", "III")


@dataclass(frozen=True)
class Statics:
    """Static equilibrium with the hoist vertical.

    Attributes
    ----------
    F_s : ndarray, shape (3,)
        Pre-tensions F1s, F2s, F3s [N].
    delta : ndarray, shape (3,)
        Thresholds delta1..delta3 [N] (half-width of the eq. 24 band).
    hoist_tension : float
        Hoist cable tension at rest [N].
    directions : ndarray, shape (3, 3)
        Unit vectors from P to the anchors F, N, S, crane frame.
    lengths : ndarray, shape (3,)
        Tagline lengths at rest [m].
    residual : ndarray, shape (3,)
        Net force on the payload at rest [N] (zero unless tensions were set by hand).
    derived : tuple of str
        Names of the values that came from the statics rather than the configuration.
    """

    F_s: np.ndarray
    delta: np.ndarray
    hoist_tension: float
    directions: np.ndarray
    lengths: np.ndarray
    residual: np.ndarray
    derived: tuple[str, ...]

    def band_warnings(self) -> list[str]:
        """Lines for taglines whose eq. 24 band reaches below zero (``delta_k > F_ks``)."""
        return [f"tagline {TAGLINES[k]}: band {self.F_s[k] - self.delta[k]:.4g}-"
                f"{self.F_s[k] + self.delta[k]:.4g} N reaches below 0 (delta{k + 1} > F{k + 1}s):"
                f" the law will ask for a push, held at 0 (slack)"
                for k in range(3) if self.delta[k] > self.F_s[k]]

    def balance_warning(self, tol: float = 1e-9) -> str | None:
        """A line saying the payload is out of balance at rest (pre-tensions set by hand)."""
        net = float(np.linalg.norm(self.residual))
        if net <= tol * max(1.0, self.hoist_tension):
            return None
        return (f"the set pre-tensions do not balance the payload at rest: net force "
                f"{net:.4g} N ({', '.join(f'{v:.4g}' for v in self.residual)} N); it starts "
                f"swinging even without ship motion")

    def as_dict(self) -> dict[str, float]:
        """Flat ``{name: value}`` in newtons, as printed by ``cditm statics``."""
        out = {f"F{k + 1}s": float(self.F_s[k]) for k in range(3)}
        out |= {f"delta{k + 1}": float(self.delta[k]) for k in range(3)}
        out["hoist_tension"] = float(self.hoist_tension)
        return out


def solve_statics(config: Config) -> Statics:
    """Pre-tensions, thresholds and hoist tension at rest (eq. 24, model.md section 5).

    Raises
    ------
    StaticsError
        If a pre-tension comes out <= 0, or the hoist would have to push.
    """
    geo = crane_geometry(config)
    p = geo.D - np.array([0.0, 0.0, config.L_PD])
    d = geo.anchors - p
    lengths = np.linalg.norm(d, axis=1)
    for k in range(3):
        if not lengths[k] > 1e-9 * config.L_PD:
            raise StaticsError(
                f"tagline {TAGLINES[k]} has zero length at rest (its anchor sits on the payload; "
                f"change L_EF, beta1, L_MN, beta2 or L_PD)"
            )
    if (config.F2s is None) != (config.F3s is None):
        raise StaticsError(
            "set both F2s and F3s or neither: with one of them fixed the other cannot balance "
            "the payload at rest in both horizontal directions"
        )
    n = d / lengths[:, None]
    derived = []
    f = np.array([config.F1s, np.nan, np.nan])
    if config.F2s is None or config.F3s is None:
        a = n[1:, :2].T  # columns: horizontal directions of II and III
        if abs(np.linalg.det(a)) < 1e-12:
            raise StaticsError(
                "taglines II and III are parallel in plan view (L_HM, L_MN, beta2): "
                "the static pre-tensions F2s, F3s are undetermined"
            )
        sol = np.linalg.solve(a, -config.F1s * n[0, :2])
        for k, name in ((1, "F2s"), (2, "F3s")):
            if getattr(config, name) is None:
                f[k] = sol[k - 1]
                derived.append(name)
    if config.F2s is not None:
        f[1] = config.F2s
    if config.F3s is not None:
        f[2] = config.F3s
    for k in (1, 2):
        if not f[k] > 0.0:
            raise StaticsError(
                f"infeasible pre-tension: static equilibrium with F1s={config.F1s:g} N gives "
                f"F{k + 1}s={f[k]:.4g} N <= 0 (tagline {TAGLINES[k]} would have to push to "
                f"balance tagline I's horizontal pull; change beta1, L_EF, beta2, L_MN or "
                f"theta2y)"
            )
    delta = np.empty(3)
    delta[0] = config.delta1
    for k, name in ((1, "delta2"), (2, "delta3")):
        value = getattr(config, name)
        if value is None:
            value = config.delta1 * f[k] / config.F1s
            derived.append(name)
        delta[k] = value
    weight = config.m_P * config.g
    hoist = weight - float(f @ n[:, 2])
    if not hoist > 0.0:
        raise StaticsError(
            f"infeasible pre-tension: the taglines lift {float(f @ n[:, 2]):.4g} N, more than "
            f"the payload weight m_P*g={weight:.4g} N (the hoist would have to push); lower F1s"
        )
    residual = f @ n + np.array([0.0, 0.0, hoist - weight])
    return Statics(
        F_s=f, delta=delta, hoist_tension=hoist, directions=n, lengths=lengths,
        residual=residual, derived=tuple(derived),
    )
