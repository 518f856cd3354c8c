"""A MuJoCo model of the CDITM payload, driven the way a MuJoCo user would drive it.

The system (docs/model.md sections 1-5) as MuJoCo bodies:

- ``ship``: the ship frame, on a roll hinge about y0 (and, if pitch is non-zero, a pitch hinge
  about x1 below it), so that a point X1 fixed in the ship sits at ``R01^T X1`` (eq. 3;
  the passive ``Ry(t)^T`` is MuJoCo's active rotation by ``t`` about +y). The hinges are
  *kinematic*: each step their position and velocity are set to the prescribed
  ``A sin(2 pi t / T)`` and its rate, and a huge armature with the feed-forward generalised
  force ``armature * theta''(t)`` makes their acceleration the prescribed one (the payload's
  reaction changes it by ~1e-8 of itself). Unlike a mocap body, this gives MuJoCo the base's true
  velocity and acceleration, which the pendulum must feel.
- the jib tip D and the anchors F, N, S are sites on the ship body
  (``X1 = P2 + Rz(theta2z)^T X2``);
- ``payload``: the hoist is a ball joint at D with the point mass m_P on a rigid massless link
  of length L_PD (a joint-space constraint: exact inextensibility, no constraint softness);
  a tiny isotropic rotational inertia (``PAYLOAD_INERTIA``) keeps the body valid and adds
  ~1e-8 of m L^2;
- tagline forces: each step ``mj_step1`` computes positions and velocities (framepos /
  framelinvel sensors of P and the anchors), Python evaluates eq. 24
  ``|F_k| = F_ks + clip(c dL_k/dt, -delta_k, delta_k)`` and writes the resultant into
  ``xfrc_applied`` of the payload (at its centre of mass), and ``mj_step2`` integrates. For the
  RK4 integrator (which the step1/step2 split does not support) ``mj_step1`` is followed by a full
  ``mj_step``; either way the tagline force and the base acceleration are held for the step.

Output: the crane-frame swing (eq. 1) ``r2 = Rz(theta2z) r1`` with ``r1`` the link vector in the
ship frame, i.e. the ball-joint rotation applied to ``[0, 0, -L]``.
"""

from __future__ import annotations

import math

import numpy as np

try:
    import mujoco
except ImportError:  # pragma: no cover - optional benchmark extra
    mujoco = None

BASE_ARMATURE = 1e10  # [kg m^2] makes the kinematic hinges follow the feed-forward exactly
PAYLOAD_INERTIA = 1e-6  # [kg m^2] isotropic, about the payload's centre of mass


def available() -> bool:
    return mujoco is not None


def version() -> str | None:
    return None if mujoco is None else mujoco.__version__


def _vec(v) -> str:
    return " ".join(f"{x:.17g}" for x in v)


def build_xml(case, timestep: float, integrator: str = "Euler") -> str:
    """MJCF of the system for a :class:`engines_scipy.Case`-like ``case``."""
    c = math.cos(case.slew)
    s = math.sin(case.slew)
    rz_t = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # Rz(theta2z)^T (passive)
    ship_pts = case.P2 + case.points @ rz_t.T  # D, F, N, S in the ship frame
    pitch = case.pitch_amp != 0.0
    sites = "\n".join(
        f'      <site name="{n}" pos="{_vec(p)}" size="0.01"/>'
        for n, p in zip("DFNS", ship_pts, strict=True)
    )
    inner = f"""
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
{sites}
      <body name="payload" pos="{_vec(ship_pts[0])}">
        <joint name="hoist" type="ball"/>
        <inertial pos="0 0 {-case.L:.17g}" mass="{case.m:.17g}"
                  diaginertia="{PAYLOAD_INERTIA} {PAYLOAD_INERTIA} {PAYLOAD_INERTIA}"/>
        <site name="P" pos="0 0 {-case.L:.17g}" size="0.02"/>
      </body>"""
    if pitch:
        inner = f"""
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <body name="pitch">
        <joint name="pitch" type="hinge" axis="1 0 0" armature="{BASE_ARMATURE}"/>{inner}
      </body>"""
    sensors = "\n".join(
        f'    <framepos objtype="site" objname="{n}"/>\n'
        f'    <framelinvel objtype="site" objname="{n}"/>'
        for n in "PFNS"
    )
    return f"""<mujoco model="cditm">
  <option timestep="{timestep:.17g}" gravity="0 0 {-case.g:.17g}" integrator="{integrator}">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="ship">
      <joint name="roll" type="hinge" axis="0 1 0" armature="{BASE_ARMATURE}"/>{inner}
    </body>
  </worldbody>
  <sensor>
{sensors}
  </sensor>
</mujoco>
"""


class MujocoModel:
    """Compiled model plus the per-step driver for one case and timestep."""

    build = staticmethod(build_xml)

    def __init__(self, case, timestep: float, integrator: str = "Euler"):
        if mujoco is None:
            raise RuntimeError("mujoco not installed")
        self.case = case
        self.h = timestep
        self.integrator = integrator
        self.model = mujoco.MjModel.from_xml_string(self.build(case, timestep, integrator))
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.pitch = case.pitch_amp != 0.0
        self.roll_dof = m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "roll")]
        self.pitch_dof = (m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "pitch")]
                          if self.pitch else None)
        hoist = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "hoist")
        self.hoist_qadr = m.jnt_qposadr[hoist]
        self.hoist_dadr = m.jnt_dofadr[hoist]
        self.payload = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "payload")

    def _reset(self, t_end: float, dt_out: float) -> tuple[int, int]:
        """Steps per output sample and number of samples; the MuJoCo state back to start."""
        h = self.h
        stride = round(dt_out / h)
        if abs(stride * h - dt_out) > 1e-9 * dt_out:
            raise ValueError(f"timestep {h} must divide dt_out {dt_out}")
        mujoco.mj_resetData(self.model, self.data)
        return stride, round(t_end / dt_out)

    def run(self, t_end: float = 30.0, dt_out: float = 0.01):
        """Simulate from the plumb payload moving with the jib tip; (t, psi_i, psi_o) [deg]."""
        c, m, d, h = self.case, self.model, self.data, self.h
        stride, n_out = self._reset(t_end, dt_out)
        w = 2.0 * math.pi / c.period
        ax, ay = c.pitch_amp, c.roll_amp
        rdof, pdof = self.roll_dof, self.pitch_dof
        rq = m.jnt_qposadr[m.dof_jntid[rdof]]
        pq = m.jnt_qposadr[m.dof_jntid[pdof]] if self.pitch else None
        qpos, qvel, qfrc = d.qpos, d.qvel, d.qfrc_applied
        xfrc = d.xfrc_applied[self.payload]
        sens = d.sensordata  # P, F, N, S x (framepos, framelinvel)
        # Plain floats: for three taglines this is ~2x faster than small NumPy arrays.
        F_s, delta, cd = [float(x) for x in c.F_s], [float(x) for x in c.delta], c.c_damp
        arm = BASE_ARMATURE
        # Plumb payload, link not rotating in the inertial frame (inertial swing rates zero).
        qvel[self.hoist_dadr:self.hoist_dadr + 3] = (-ax * w, -ay * w, 0.0)
        quats = np.empty((n_out + 1, 4))
        quats[0] = qpos[self.hoist_qadr:self.hoist_qadr + 4]
        step1, step2 = mujoco.mj_step1, mujoco.mj_step2
        full_step = mujoco.mj_step if self.integrator.upper() == "RK4" else None
        k = 0
        for j in range(1, n_out + 1):
            for _ in range(stride):
                t = k * h
                sn, cs = math.sin(w * t), math.cos(w * t)
                qpos[rq] = ay * sn
                qvel[rdof] = ay * w * cs
                qfrc[rdof] = -arm * ay * w * w * sn
                if pdof is not None:
                    qpos[pq] = ax * sn
                    qvel[pdof] = ax * w * cs
                    qfrc[pdof] = -arm * ax * w * w * sn
                step1(m, d)
                px, py, pz, vx, vy, vz, *anchors = sens.tolist()
                fx = fy = fz = 0.0
                for q in range(3):
                    ax_, ay_, az_, avx, avy, avz = anchors[6 * q:6 * q + 6]
                    dx, dy, dz = ax_ - px, ay_ - py, az_ - pz
                    lk = math.sqrt(dx * dx + dy * dy + dz * dz)
                    dx, dy, dz = dx / lk, dy / lk, dz / lk
                    ldot = dx * (avx - vx) + dy * (avy - vy) + dz * (avz - vz)
                    dl = delta[q]
                    tens = F_s[q] + min(max(cd * ldot, -dl), dl)
                    if tens < 0.0:
                        tens = 0.0
                    fx += tens * dx
                    fy += tens * dy
                    fz += tens * dz
                xfrc[0] = fx
                xfrc[1] = fy
                xfrc[2] = fz
                if full_step is None:
                    step2(m, d)
                else:
                    full_step(m, d)
                k += 1
            quats[j] = qpos[self.hoist_qadr:self.hoist_qadr + 4]
        t = np.arange(n_out + 1) * dt_out
        return (t, *self.crane_swing_deg(quats))

    def crane_swing_deg(self, quats: np.ndarray):
        """Crane-frame swing [deg] from ball-joint quaternions (w, x, y, z) relative to the ship."""
        c = self.case
        qw, qx, qy, qz = quats.T
        # Third column of the rotation matrix times -L: the link in the ship frame.
        r1 = -c.L * np.stack([2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx),
                              1 - 2 * (qx * qx + qy * qy)])
        cs, sn = math.cos(c.slew), math.sin(c.slew)
        r2 = np.stack([cs * r1[0] + sn * r1[1], -sn * r1[0] + cs * r1[1], r1[2]])
        psi_o = -np.arcsin(np.clip(r2[1] / c.L, -1.0, 1.0))
        psi_i = np.arctan2(r2[0], -r2[2])
        return np.degrees(psi_i), np.degrees(psi_o)


def build_native_xml(case, timestep: float, integrator: str = "RK4") -> str:
    """MJCF in which MuJoCo computes everything itself (no Python in the step loop).

    - The ship hinges are harmonic oscillators: armature ``A`` and joint stiffness
      ``A omega^2`` with initial rate ``amp * omega`` give ``theta = amp sin(omega t)``
      (up to the payload's reaction, ~1e-8 of it, and the integrator's own error).
    - Each tagline is a spatial tendon from its anchor site to the payload with a general
      actuator: force ``bias0 + bias2 * dL/dt`` clamped to ``forcerange``, i.e.
      ``-(F_ks + clip(c dL/dt, -delta_k, delta_k))`` along the tendon (positive lengthens);
      it is evaluated in every integrator stage.
    """
    w = 2.0 * math.pi / case.period
    stiff = BASE_ARMATURE * w * w
    xml = build_xml(case, timestep, integrator)
    xml = xml.replace(f'armature="{BASE_ARMATURE}"',
                      f'armature="{BASE_ARMATURE}" stiffness="{stiff:.17g}"')
    tendons = "\n".join(
        f'    <spatial name="line{k}"><site site="{n}"/><site site="P"/></spatial>'
        for k, n in enumerate("FNS")
    )
    acts = "\n".join(
        f'    <general tendon="line{k}" gainprm="0" biastype="affine" '
        f'biasprm="{-fs:.17g} 0 {-case.c_damp:.17g}" forcelimited="true" '
        f'forcerange="{-fs - dl:.17g} {-fs + dl:.17g}"/>'
        for k, (fs, dl) in enumerate(zip(case.F_s, case.delta, strict=True))
    )
    return xml.replace("  <sensor>", f"  <tendon>\n{tendons}\n  </tendon>\n"
                                     f"  <actuator>\n{acts}\n  </actuator>\n  <sensor>")


class NativeMujocoModel(MujocoModel):
    """The same system with the ship motion and the taglines inside MuJoCo (see
    :func:`build_native_xml`); Python only calls ``mj_step(m, d, nstep)`` per output sample."""

    build = staticmethod(build_native_xml)

    def __init__(self, case, timestep: float, integrator: str = "RK4"):
        if min(case.F_s - case.delta) < 0.0:
            raise ValueError("a tension band reaching below zero needs the Python-loop model")
        super().__init__(case, timestep, integrator)

    def run(self, t_end: float = 30.0, dt_out: float = 0.01):
        c, m, d = self.case, self.model, self.data
        stride, n_out = self._reset(t_end, dt_out)
        w = 2.0 * math.pi / c.period
        d.qvel[self.roll_dof] = c.roll_amp * w
        if self.pitch:
            d.qvel[self.pitch_dof] = c.pitch_amp * w
        d.qvel[self.hoist_dadr:self.hoist_dadr + 3] = (-c.pitch_amp * w, -c.roll_amp * w, 0.0)
        qa = self.hoist_qadr
        quats = np.empty((n_out + 1, 4))
        quats[0] = d.qpos[qa:qa + 4]
        step = mujoco.mj_step
        for j in range(1, n_out + 1):
            step(m, d, stride)
            quats[j] = d.qpos[qa:qa + 4]
        t = np.arange(n_out + 1) * dt_out
        return (t, *self.crane_swing_deg(quats))
