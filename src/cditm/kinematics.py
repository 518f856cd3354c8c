"""Kinematics of jib tip, tagline anchors and payload in the inertial frame (eqs. 1, 5-13).

A crane-frame point ``X2`` sits at ``X0 = 0P1 + A (P2 + Rz(theta2z)^T X2)`` in the inertial
frame, with ``A = R01^T`` (eq. 5). Velocities and accelerations follow exactly from ``A'`` and
``A''`` (:func:`cditm.frames.ship_rotation_T`); at ``theta2z = 0`` the jib-tip acceleration is
the paper's eqs. 10-12. All functions are pure and vectorised over time.

Two forms of the same kinematics live here: the NumPy functions (:func:`inertial_points`,
:func:`base_motion`, :func:`crane_rotation`, :func:`crane_frame_swing`) read like the equations
and serve users and the tests; :func:`packed_base_rows` is the compiled form the solver calls
on every grid point, checked against them in ``tests/test_kinematics.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from cditm.excitation import ShipMotion
from cditm.frames import CraneGeometry, rot, ship_rotation_T

# Layout of one row of the packed base-motion array read by the compiled dynamics.
BASE_D = slice(0, 3)  # jib tip D [m]
BASE_DD = slice(3, 6)  # D' [m/s]
BASE_DDD = slice(6, 9)  # D'' [m/s^2]
BASE_ANCHORS = slice(9, 18)  # F, N, S [m], row-major (3 anchors x 3 coordinates)
BASE_ANCHOR_VEL = slice(18, 27)  # F', N', S' [m/s]
BASE_R02 = slice(27, 36)  # crane rotation R02, row-major (model.md section 1)
BASE_ANGLES = slice(36, 39)  # ship pitch, roll, yaw [rad]
BASE_ORIGIN = slice(39, 42)  # ship origin O1 [m]
BASE_WIDTH = 42


@dataclass(frozen=True)
class BaseMotion:
    """Motion of the points the payload hangs from and is pulled to, inertial frame.

    Attributes
    ----------
    D, D_dot, D_ddot : ndarray, shape (n, 3)
        Jib tip position [m], velocity [m/s] and acceleration [m/s^2].
    anchors, anchor_vel : ndarray, shape (n, 3, 3)
        Tagline anchors F, N, S (axis 1) position [m] and velocity [m/s].
    """

    D: np.ndarray
    D_dot: np.ndarray
    D_ddot: np.ndarray
    anchors: np.ndarray
    anchor_vel: np.ndarray


def inertial_points(
    geometry: CraneGeometry, motion: ShipMotion, points: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Inertial position, velocity and acceleration of crane-frame points (eq. 5).

    Parameters
    ----------
    geometry : CraneGeometry
        Crane-frame geometry (slew and base offset).
    motion : ShipMotion
        Ship motion at n times.
    points : ndarray, shape (k, 3)
        Points in the crane frame [m].

    Returns
    -------
    pos, vel, acc : ndarray, shape (n, k, 3)
        [m], [m/s], [m/s^2] in the inertial frame.
    """
    ship = geometry.to_ship(np.atleast_2d(points))  # (k, 3) fixed in the ship frame
    a, a_dot, a_ddot = ship_rotation_T(motion.angles, motion.rates, motion.accels)
    pos = np.einsum("nij,kj->nki", a, ship) + motion.position[:, None, :]
    vel = np.einsum("nij,kj->nki", a_dot, ship) + motion.velocity[:, None, :]
    acc = np.einsum("nij,kj->nki", a_ddot, ship) + motion.acceleration[:, None, :]
    return pos, vel, acc


def base_motion(geometry: CraneGeometry, motion: ShipMotion) -> BaseMotion:
    """Jib tip D and anchors F, N, S in the inertial frame at the motion's times."""
    points = np.stack([geometry.D, geometry.F, geometry.N, geometry.S])
    pos, vel, acc = inertial_points(geometry, motion, points)
    return BaseMotion(
        D=pos[:, 0], D_dot=vel[:, 0], D_ddot=acc[:, 0],
        anchors=pos[:, 1:], anchor_vel=vel[:, 1:],
    )


def crane_rotation(geometry: CraneGeometry, motion: ShipMotion) -> np.ndarray:
    """``R02 = Rz(theta2z) R01`` (model.md section 1), shape (n, 3, 3)."""
    r01 = ship_rotation_T(motion.angles, motion.rates, motion.accels)[0].swapaxes(-1, -2)
    return rot("z", geometry.slew) @ r01


def swing_unit_vector(psi_i: np.ndarray, psi_o: np.ndarray) -> np.ndarray:
    """Unit vector from D to P for swing angles ``psi_i, psi_o`` [rad] (eqs. 1, 13).

    Returns ``[cos psi_o sin psi_i, -sin psi_o, -cos psi_o cos psi_i]``, shape (..., 3), in
    the frame the angles are measured in.
    """
    psi_i, psi_o = np.asarray(psi_i), np.asarray(psi_o)
    co = np.cos(psi_o)
    return np.stack([co * np.sin(psi_i), -np.sin(psi_o), -co * np.cos(psi_i)], axis=-1)


def swing_angles(r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Swing angles ``(psi_i, psi_o)`` [rad] of the vector ``r = P - D`` (..., 3).

    Inverse of :func:`swing_unit_vector`: ``psi_o = -asin(r_y / |r|)``,
    ``psi_i = atan2(r_x, -r_z)``; in-plane angle in (-pi, pi], out-of-plane in [-pi/2, pi/2].
    """
    r = np.asarray(r, dtype=float)
    length = np.linalg.norm(r, axis=-1)
    psi_o = -np.arcsin(np.clip(r[..., 1] / length, -1.0, 1.0))
    psi_i = np.arctan2(r[..., 0], -r[..., 2])
    return psi_i, psi_o


def crane_frame_swing(
    geometry: CraneGeometry, motion: ShipMotion, r_inertial: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Crane-frame swing ``(psi_i, psi_o)`` [rad] of ``P - D`` given in the inertial frame.

    The crane-frame components are ``R02 (P - D)`` (eq. 1, model.md section 3): what an
    encoder on the jib measures.
    """
    r2 = np.einsum("nij,nj->ni", crane_rotation(geometry, motion), r_inertial)
    return swing_angles(r2)


def packed_base_rows(geometry: CraneGeometry, motion: ShipMotion) -> np.ndarray:
    """Base motion at the motion's times in the :data:`BASE_WIDTH` row layout (compiled).

    The same quantities as :func:`base_motion` and :func:`crane_rotation`, computed in one
    compiled pass without temporaries: this runs on every solver grid point.
    """
    points = np.stack([geometry.D, geometry.F, geometry.N, geometry.S])
    ship = np.ascontiguousarray(geometry.to_ship(points))
    out = np.empty((motion.t.size, BASE_WIDTH))
    _fill_base_rows(
        np.ascontiguousarray(motion.angles), np.ascontiguousarray(motion.rates),
        np.ascontiguousarray(motion.accels), np.ascontiguousarray(motion.position),
        np.ascontiguousarray(motion.velocity), np.ascontiguousarray(motion.acceleration),
        ship, np.ascontiguousarray(rot("z", geometry.slew)), out,
    )
    return out


@njit(cache=True, nogil=True)
def _rot_T_derivs(axis, th, w, al, m0, m1, m2):  # pragma: no cover - compiled
    """Transpose of the eq. 2 matrix about ``axis`` (0 x, 1 y, 2 z) and its time derivatives."""
    c, s = math.cos(th), math.sin(th)
    for i in range(3):
        for j in range(3):
            m0[i, j] = 0.0
            m1[i, j] = 0.0
            m2[i, j] = 0.0
    a, b = (1, 2) if axis == 0 else ((0, 2) if axis == 1 else (0, 1))
    sign = -1.0 if axis == 1 else 1.0
    m0[axis, axis] = 1.0
    # Transposed: the +sign*s entry of eq. 2 at (a, b) moves to (b, a).
    for mat, cc, ss in ((m0, c, s), (m1, -s * w, c * w),
                        (m2, -c * w * w - s * al, -s * w * w + c * al)):
        mat[a, a] = cc
        mat[b, b] = cc
        mat[b, a] = sign * ss
        mat[a, b] = -sign * ss


@njit(cache=True, nogil=True)
def _mul(a, b, out, scale, accumulate):  # pragma: no cover - compiled
    """``out (+)= scale * a @ b`` for 3 x 3 matrices."""
    for i in range(3):
        for j in range(3):
            v = scale * (a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j])
            out[i, j] = out[i, j] + v if accumulate else v


@njit(cache=True, nogil=True)
def _fill_base_rows(angles, rates, accels, pos, vel, acc, ship, rz, out):  # pragma: no cover
    m = np.empty((15, 3, 3))  # work matrices, allocated once
    z0, z1, z2, y0, y1, y2, x0, x1, x2 = m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]
    zy0, zy1, zy2, a, ad, add = m[9], m[10], m[11], m[12], m[13], m[14]
    for n in range(out.shape[0]):
        _rot_T_derivs(2, angles[n, 2], rates[n, 2], accels[n, 2], z0, z1, z2)
        _rot_T_derivs(1, angles[n, 1], rates[n, 1], accels[n, 1], y0, y1, y2)
        _rot_T_derivs(0, angles[n, 0], rates[n, 0], accels[n, 0], x0, x1, x2)
        # A = (Rz^T Ry^T) Rx^T = R01^T and its derivatives by the product rule (eq. 5).
        _mul(z0, y0, zy0, 1.0, False)
        _mul(z1, y0, zy1, 1.0, False)
        _mul(z0, y1, zy1, 1.0, True)
        _mul(z2, y0, zy2, 1.0, False)
        _mul(z0, y2, zy2, 1.0, True)
        _mul(z1, y1, zy2, 2.0, True)
        _mul(zy0, x0, a, 1.0, False)
        _mul(zy1, x0, ad, 1.0, False)
        _mul(zy0, x1, ad, 1.0, True)
        _mul(zy2, x0, add, 1.0, False)
        _mul(zy1, x1, add, 2.0, True)
        _mul(zy0, x2, add, 1.0, True)
        for p in range(4):  # D, F, N, S
            for i in range(3):
                r0 = pos[n, i]
                r1 = vel[n, i]
                r2 = acc[n, i]
                for j in range(3):
                    r0 += a[i, j] * ship[p, j]
                    r1 += ad[i, j] * ship[p, j]
                    r2 += add[i, j] * ship[p, j]
                if p == 0:
                    out[n, i] = r0
                    out[n, 3 + i] = r1
                    out[n, 6 + i] = r2
                else:
                    out[n, 9 + 3 * (p - 1) + i] = r0
                    out[n, 18 + 3 * (p - 1) + i] = r1
        for i in range(3):  # R02 = Rz(theta2z) A^T
            for j in range(3):
                out[n, 27 + 3 * i + j] = (
                    rz[i, 0] * a[j, 0] + rz[i, 1] * a[j, 1] + rz[i, 2] * a[j, 2]
                )
            out[n, 36 + i] = angles[n, i]
            out[n, 39 + i] = pos[n, i]
