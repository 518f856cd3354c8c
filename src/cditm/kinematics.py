"""Kinematics of jib tip, tagline anchors and payload in the inertial frame (eqs. 1, 5-13).

A crane-frame point ``X2`` sits at ``X0 = 0P1 + A (P2 + Rz(theta2z)^T X2)`` in the inertial
frame, with ``A = R01^T`` (eq. 5). Velocities and accelerations follow exactly from ``A'`` and
``A''`` (:func:`cditm.frames.ship_rotation_T`); at ``theta2z = 0`` the jib-tip acceleration is
the paper's eqs. 10-12. All functions are pure and vectorised over time.

These NumPy functions read like the equations and serve users and the tests; the compiled form
the solver calls on every grid point is :mod:`cditm.core.base`, checked against them in
``tests/test_kinematics.py``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cditm.excitation import ShipMotion
from cditm.frames import CraneGeometry, rot, ship_rotation_T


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
    """``R02 = Rz(theta2z) R01`` (docs/model.md section 1), shape (n, 3, 3)."""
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

    The crane-frame components are ``R02 (P - D)`` (eq. 1, docs/model.md section 3): what an
    encoder on the jib measures.
    """
    r2 = np.einsum("nij,nj->ni", crane_rotation(geometry, motion), r_inertial)
    return swing_angles(r2)
