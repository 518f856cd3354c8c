"""One base-motion row from ship angles, rates and accelerations, in NumPy (complex-step safe).

The same quantities as the compiled :func:`cditm.core.base.fill_rows` (eq. 5 and its exact time
derivatives by the product rule; layout :mod:`cditm.core.layout`), written with NumPy
functions only, so that a complex perturbation of an angle, a rate or an acceleration carries
its derivative through (complex-step differentiation, Martins, Sturdza & Alonso, ACM TOMS
29(3), 2003). ``tests/test_linear_model.py`` checks it against the compiled rows.

Inertial point of a ship-frame point ``s``: ``X0 = 0P1 + A s`` with ``A = R01^T = Rz^T Ry^T
Rx^T`` (eq. 5), so ``X0' = A' s`` and ``X0'' = A'' s``; the crane rotation is ``R02 = Rz(theta2z)
A^T`` (model.md section 1).
"""

from __future__ import annotations

import numpy as np

from cditm.core.layout import (
    B_ANGLES,
    B_D,
    B_DA,
    B_DV,
    B_LINE_W,
    B_LINES,
    B_ORIGIN,
    B_R02,
    base_width,
)


def _rot_t(axis: int, th: complex, order: int) -> np.ndarray:
    """``order``-th derivative (0, 1, 2) in the angle of the transposed eq. 2 matrix."""
    c, s = np.cos(th), np.sin(th)
    if order == 1:
        c, s = -s, c
    elif order == 2:
        c, s = -c, -s
    m = np.zeros((3, 3), dtype=complex)
    m[axis, axis] = 1.0 if order == 0 else 0.0
    a, b = ((1, 2), (0, 2), (0, 1))[axis]
    sign = -1.0 if axis == 1 else 1.0  # eq. 2: Ry has -s above the diagonal
    m[a, a] = c
    m[b, b] = c
    m[b, a] = sign * s  # transposed
    m[a, b] = -sign * s
    return m


def ship_rotation(angles: np.ndarray, rates: np.ndarray, accels: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A = R01^T`` and its first and second time derivatives (eq. 5), complex-step safe.

    Parameters
    ----------
    angles, rates, accels : array_like, shape (3,)
        Ship pitch theta1x, roll theta1y, yaw theta1z [rad], their rates [rad/s] and
        accelerations [rad/s^2] (real or complex).
    """
    factors = []
    for axis in (2, 1, 0):  # Rz^T, Ry^T, Rx^T
        th, w, al = angles[axis], rates[axis], accels[axis]
        m0, m1, m2 = (_rot_t(axis, th, k) for k in range(3))
        factors.append((m0, m1 * w, m2 * w * w + m1 * al))
    (z0, z1, z2), (y0, y1, y2), (x0, x1, x2) = factors
    a = z0 @ y0 @ x0
    ad = z1 @ y0 @ x0 + z0 @ y1 @ x0 + z0 @ y0 @ x1
    add = (z2 @ y0 @ x0 + z0 @ y2 @ x0 + z0 @ y0 @ x2
           + 2.0 * (z1 @ y1 @ x0 + z1 @ y0 @ x1 + z0 @ y1 @ x1))
    return a, ad, add


def base_row(ship_points: np.ndarray, slew: np.ndarray, angles: np.ndarray,
             rates: np.ndarray, accels: np.ndarray) -> np.ndarray:
    """One base-motion row (layout :mod:`cditm.core.layout`) with the ship origin fixed.

    Parameters
    ----------
    ship_points : ndarray, shape (n_lines + 1, 3)
        Jib tip D then the tagline anchors in the ship frame [m] (``Problem.ship_points``).
    slew : ndarray, shape (3, 3)
        ``Rz(theta2z)`` (eq. 2).
    angles, rates, accels : array_like, shape (3,)
        Ship pitch, roll, yaw [rad], rates [rad/s], accelerations [rad/s^2].

    Returns
    -------
    ndarray, shape (1, base_width), complex
    """
    angles, rates, accels = (np.asarray(v, dtype=complex) for v in (angles, rates, accels))
    a, ad, add = ship_rotation(angles, rates, accels)
    n_lines = ship_points.shape[0] - 1
    row = np.zeros((1, base_width(n_lines)), dtype=complex)
    pos, vel, acc = ship_points @ a.T, ship_points @ ad.T, ship_points @ add.T
    row[0, B_D:B_D + 3] = pos[0]
    row[0, B_DV:B_DV + 3] = vel[0]
    row[0, B_DA:B_DA + 3] = acc[0]
    for k in range(n_lines):
        c = B_LINES + B_LINE_W * k
        row[0, c:c + 3] = pos[k + 1]
        row[0, c + 3:c + 6] = vel[k + 1]
    row[0, B_R02:B_R02 + 9] = (slew @ a.T).ravel()
    row[0, B_ANGLES:B_ANGLES + 3] = angles
    row[0, B_ORIGIN:B_ORIGIN + 3] = 0.0
    return row
