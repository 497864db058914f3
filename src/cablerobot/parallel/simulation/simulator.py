"""Closed-loop simulation of a parallel robot: platform, elastic cables, pulleys, drives, sensors.

Physics: fixed step ``dt`` (1 ms by default, at most 1 ms), semi-implicit (symplectic) Euler — the
velocities are updated from the forces at the start of the step, then the positions from the new
velocities. Coulomb and viscous friction of the drives are integrated implicitly (a motor whose
driving torque is below the Coulomb level sticks exactly instead of chattering). Rigid-body
rotation uses the Newton–Euler equations about the composite centre of mass with the body-frame
inertia, and the orientation quaternion is advanced by the exact exponential of ``ω dt``.

Control: every ``control_period`` (10 ms by default, a whole number of physics steps) the sensors
are read (:class:`~cablerobot.parallel.simulation.interface.Measurements`), the controller is called
and its torques are held (zero-order hold) after saturation at the drives' peak torque; a drive at
its speed limit refuses torque that would speed it up further, and a motor's speed never exceeds
the limit (the servo drive's fast speed loop holds it there, absorbing the excess). Everything random (sensor noise and
calibration errors) comes from one ``numpy.random.Generator`` seeded by ``seed``: a run is
deterministic for a seed.

Homing: ``q = 0`` at the trajectory's start pose X₀. The plant's rest lengths at ``q = 0`` are
those which, with the real cable paths (pulleys), hold the platform still at X₀ under the initial
load with the minimum-norm non-negative tension distribution; the simulation starts there at rest.
The controllers' ``l_zero`` is their own model length (fixed exit points) at X₀.

The inner loop is written for speed (about 60 000 steps × 8 cables in well under 2 s): small
preallocated NumPy arrays for the per-cable quantities, plain floats for the 6-DoF body.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.optimize import lsq_linear

from cablerobot.parallel.dynamics import gravity_wrench
from cablerobot.parallel.simulation.interface import (
    Controller,
    Measurements,
    Trajectory,
    as_torques,
)
from cablerobot.parallel.simulation.payloads import Body, Payload, composite_body
from cablerobot.parallel.simulation.plant import Plant, SimulationSetupError
from cablerobot.parallel.simulation.result import SimulationResult
from cablerobot.parallel.simulation.sensors import Dynamometers, Encoders
from cablerobot.spatial import FloatArray, matrix_to_rpy

if TYPE_CHECKING:
    from cablerobot.parallel.robot import ParallelRobot

__all__ = ["Simulator", "homing_tensions", "simulate"]

#: Largest physics step accepted (s).
MAX_DT = 1e-3


def homing_tensions(wrench_matrix: FloatArray, wrench: FloatArray) -> FloatArray:
    """Minimum-norm non-negative tensions with ``W t = −w`` (N), shape ``(m,)``.

    Parameters
    ----------
    wrench_matrix : ndarray, shape (6, m)
    wrench : ndarray, shape (6,)
        The wrench to balance (gravity), about P in Fb (N, N·m).
    """
    t = np.asarray(np.linalg.lstsq(wrench_matrix, -wrench, rcond=None)[0], dtype=np.float64)
    if np.all(t >= 0.0):
        return t
    m = wrench_matrix.shape[1]
    reg = 1e-3
    a = np.vstack([wrench_matrix, reg * np.eye(m)])
    b = np.concatenate([-wrench, np.zeros(m)])
    sol: FloatArray = lsq_linear(a, b, bounds=(0.0, np.inf)).x
    return sol


def _quat_from_rpy(rpy: FloatArray) -> list[float]:
    r, p, y = (0.5 * float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    return [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]


def _quat_to_matrix(q: FloatArray) -> FloatArray:
    """Rotation matrices ``(..., 3, 3)`` of unit quaternions ``(..., 4)`` ``[w, x, y, z]``."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out = np.empty((*q.shape[:-1], 3, 3))
    out[..., 0, 0] = 1 - 2 * (y * y + z * z)
    out[..., 0, 1] = 2 * (x * y - w * z)
    out[..., 0, 2] = 2 * (x * z + w * y)
    out[..., 1, 0] = 2 * (x * y + w * z)
    out[..., 1, 1] = 1 - 2 * (x * x + z * z)
    out[..., 1, 2] = 2 * (y * z - w * x)
    out[..., 2, 0] = 2 * (x * z - w * y)
    out[..., 2, 1] = 2 * (y * z + w * x)
    out[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return out


class Simulator:
    """Simulates a robot along a trajectory under a controller.

    Parameters
    ----------
    robot : ParallelRobot
        The robot, with ``drives``, ``cable_model`` and ``sensors`` sections (and ``pulleys`` for the
        swivel pulleys). Its fixed exit points are the controllers' model.
    payloads : sequence of Payload
        Loads attached to / released from the platform at their times.
    pulleys : bool
        Simulate the swivel pulleys of the robot file (default True); False uses fixed exit points.
    dt : float
        Physics step (s), ≤ 1 ms.
    control_period : float
        Control period (s), a whole multiple of ``dt``.
    seed : int
        Seed of every random draw (sensor calibration errors and noise).
    plant : Plant, optional
        Replace the plant built from ``robot`` (then ``pulleys`` is ignored).
    pulley_update_period : float, optional
        How often the pulleys' geometry (swivel angle, wrap, real exit point) is recomputed (s),
        a whole multiple of ``dt``; default the control period. In between, the straight span
        starts from the held exit point. Because the cable leaves the pulley tangentially, holding
        the exit point changes the path length only to second order in the exit point's motion
        (below 10⁻⁸ m over 10 ms on the CAROCA test path; the tests compare with an update at every
        step).
    """

    def __init__(
        self,
        robot: ParallelRobot,
        *,
        payloads: Sequence[Payload] = (),
        pulleys: bool = True,
        dt: float = 1e-3,
        control_period: float = 1e-2,
        seed: int = 0,
        plant: Plant | None = None,
        pulley_update_period: float | None = None,
    ) -> None:
        if not (0.0 < dt <= MAX_DT):
            raise SimulationSetupError(f"dt = {dt} s; expected 0 < dt <= {MAX_DT} s")
        ratio = control_period / dt
        if control_period <= 0.0 or abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise SimulationSetupError(
                f"control_period = {control_period} s must be a whole multiple of dt = {dt} s"
            )
        self.robot = robot
        self.plant = plant if plant is not None else Plant.from_robot(robot, pulleys=pulleys)
        if self.plant.num_cables != robot.num_cables:
            raise SimulationSetupError(
                f"plant has {self.plant.num_cables} cables, robot {robot.num_cables}"
            )
        self.payloads = tuple(payloads)
        self.dt = float(dt)
        self.control_period = float(control_period)
        self.steps_per_control = round(ratio)
        pul = control_period if pulley_update_period is None else pulley_update_period
        pul_ratio = pul / dt
        if pul <= 0.0 or abs(pul_ratio - round(pul_ratio)) > 1e-9 * pul_ratio:
            raise SimulationSetupError(
                f"pulley_update_period = {pul} s must be a whole multiple of dt = {dt} s"
            )
        self.pulley_update_steps = round(pul_ratio)
        self.seed = int(seed)

    # ------------------------------------------------------------------ helpers
    def body_at(self, t: float) -> Body:
        """Composite mass properties of platform + payloads attached at time t (s)."""
        p = self.plant
        return composite_body(
            mass=p.mass,
            center_of_mass=p.center_of_mass,
            inertia=p.inertia,
            payloads=[pl for pl in self.payloads if pl.attached(t)],
        )

    def homing(self, start_pose: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(l_zero, rest_lengths, tensions)`` at homing on ``start_pose`` ``(6,)``: the controllers'
        model lengths (m), the plant's exit-to-anchor rest lengths at q = 0 (m), and the static
        tensions they give at the start pose (N)."""
        x0 = np.asarray(start_pose, dtype=np.float64)
        l_zero = self.robot.cable_lengths(x0)
        geo = self.plant.cable_geometry(x0)
        body = self.body_at(0.0)
        wg = gravity_wrench(x0, body.mass, body.center_of_mass)
        t0 = homing_tensions(geo.wrench_matrix, wg)
        c = self.plant.cables
        total = (geo.lengths + c.routing_length) / (1.0 + t0 / c.axial_stiffness)
        return l_zero, total - c.routing_length, t0

    # ------------------------------------------------------------------ main loop
    def run(
        self,
        trajectory: Trajectory,
        controller: Controller | None = None,
        *,
        duration: float | None = None,
        motor_angles: Callable[[FloatArray], FloatArray] | None = None,
        progress: Callable[[int, int], None] | None = None,
        controller_name: str | None = None,
        trajectory_name: str | None = None,
    ) -> SimulationResult:
        """Simulate from the trajectory's start pose, at rest, for ``duration`` (default the
        trajectory's).

        Parameters
        ----------
        trajectory : Trajectory
            Desired motion (``duration`` and vectorised ``sample(t)``); gives the start pose and the
            recorded desired pose.
        controller : Controller, optional
            Called every control period. Default: :class:`~cablerobot.parallel.simulation.pd.MotorPD`
            on this robot and trajectory.
        duration : float, optional
            Simulated time (s).
        motor_angles : callable, optional
            Open loop: prescribed motor angles ``q(t)``, ``(n,) -> (n, m)`` (rad), imposed on the
            drives at every physics step instead of a controller (the drives' dynamics and limits are
            bypassed); ``controller`` must then be None.
        progress : callable, optional
            ``progress(done, total)`` in control periods, called about 100 times.
        controller_name, trajectory_name : str, optional
            Labels for the result's metadata.

        Returns
        -------
        SimulationResult
        """
        from cablerobot.parallel.simulation.pd import MotorPD

        plant = self.plant
        m = plant.num_cables
        dt = self.dt
        n_ctrl = self.steps_per_control
        total_time = float(trajectory.duration if duration is None else duration)
        if not total_time > 0.0:
            raise SimulationSetupError(f"duration = {total_time} s; expected > 0")
        n_samples = math.floor(total_time / self.control_period + 1e-9) + 1
        n_steps = (n_samples - 1) * n_ctrl

        x0 = np.asarray(trajectory.sample(np.float64(0.0)).pose, dtype=np.float64).reshape(6)
        _, rest0, _ = self.homing(x0)

        if motor_angles is not None and controller is not None:
            raise SimulationSetupError("give either a controller or prescribed motor_angles")
        open_loop = motor_angles is not None
        if controller is None and not open_loop:
            controller = MotorPD.for_robot(self.robot, trajectory, self.control_period)
            controller_name = controller_name or "MotorPD (default)"
        if controller_name is None:
            controller_name = "open loop" if open_loop else type(controller).__name__

        rng = np.random.default_rng(self.seed)
        sens = plant.sensors
        dyn = Dynamometers(sens.dynamometer, m, rng)
        enc = Encoders(sens.encoder_counts_per_revolution, self.control_period)

        drives = plant.drives
        rw = drives.transmission
        peak = drives.peak_torque
        speed_limit = drives.speed_limit
        jd = np.asarray(drives.inertia, dtype=np.float64)
        # Drive state on the cable side, per physics step: ds = dt (R / r) q̇ (m per step).
        dtau = dt * dt * rw / jd  # Δds per N·m of motor torque
        dten = dt * dt * rw * rw / jd  # Δds per N of tension
        stick = dt * dt * rw * np.asarray(drives.coulomb_friction) / jd
        visc = 1.0 / (1.0 + dt * np.asarray(drives.viscous_friction) / jd)

        cab = plant.cables
        ea = np.asarray(cab.axial_stiffness, dtype=np.float64)
        ca_dt = np.asarray(cab.axial_damping, dtype=np.float64) / dt
        routing = np.asarray(cab.routing_length, dtype=np.float64)

        a_t = np.ascontiguousarray(plant.exit_points.T)  # (3, m)
        b1 = np.vstack([plant.anchor_points.T, np.ones((1, m))])  # (4, m): [b_i ; 1]
        pul = plant.pulleys
        use_pulleys = pul is not None and bool(np.any(pul.radius > 0.0))
        rho = np.zeros(m)
        vertical = True
        if use_pulleys:
            assert pul is not None
            rho = np.asarray(pul.radius, dtype=np.float64)
            k_t = np.ascontiguousarray(pul.axes.T)
            vertical = bool(np.allclose(pul.axes, [0.0, 0.0, 1.0]))
        # lens[0] = L0 − ρβ (rest length less the wrapped arc), lens[1] = L0 + routing
        lens = np.vstack([rest0, rest0 + routing])
        offset0 = rest0.copy()
        arc = np.zeros(m)  # ρβ, updated with the pulleys
        a_eff = a_t.copy()  # exit points the straight spans start from
        a_eff_xy, a_eff_z, a_t_xy, a_t_z = a_eff[:2], a_eff[2], a_t[:2], a_t[2]
        n_pul = self.pulley_update_steps

        # ---------------- state
        work = np.zeros((5, m))
        px, py, pz = (float(v) for v in x0[:3])
        qw, qx, qy, qz = _quat_from_rpy(x0[3:])
        vx = vy = vz = 0.0
        wx = wy = wz = 0.0
        q_presc = np.zeros((0, m))
        if open_loop:
            assert motor_angles is not None
            step_times = np.arange(n_steps + 1, dtype=np.float64) * dt
            q_presc = np.asarray(motor_angles(step_times), dtype=np.float64) * rw
            if q_presc.shape != (n_steps + 1, m):
                raise SimulationSetupError(
                    f"motor_angles(t) returned shape {q_presc.shape}; expected {(n_steps + 1, m)}"
                )
            lens += q_presc[0]
            ds_presc = np.zeros_like(q_presc)
            ds_presc[1:] = np.diff(q_presc, axis=0)

        ds = work[2]  # dt (R / r) q̇, the drives' state (with lens)
        if open_loop:
            ds[:] = ds_presc[1] if n_steps > 0 else 0.0

        # ---------------- body (changes at payload events)
        events = sorted(
            {pl.attach_time for pl in self.payloads if pl.attach_time > 0.0}
            | {pl.release_time for pl in self.payloads if math.isfinite(pl.release_time)}
        )
        events = [e for e in events if e <= total_time + 1e-12]

        def body_constants(body: Body) -> tuple[float, ...]:
            ib = body.inertia
            ibi = np.linalg.inv(ib)
            return (
                body.mass,
                *(float(v) for v in body.center_of_mass),
                *(float(v) for v in ib.ravel()),
                *(float(v) for v in ibi.ravel()),
            )

        body = self.body_at(0.0)
        (mass, cxp, cyp, czp, i00, i01, i02, i10, i11, i12, i20, i21, i22,
         j00, j01, j02, j10, j11, j12, j20, j21, j22) = body_constants(body)  # fmt: skip

        # ---------------- buffers
        rp = np.zeros((3, 4))  # [bRp | p]
        om = np.zeros((3, 4))  # −dt [ω̂ | ṗ − ω × p]: anchor displacement per step, negated
        bw1 = np.ones((4, m))  # [anchors in Fb ; 1]
        bw = bw1[:3]
        wn3 = np.empty((3, m))  # exit point − anchor
        u = np.empty((3, m))
        vb = np.empty((3, m))
        f3 = np.empty((3, m))
        length = np.empty(m)
        tmp = np.empty(m)
        tmp2 = np.empty(m)
        slack = np.empty(m)
        hh = np.empty(m)
        bh = np.empty(m)
        dd = np.empty(m)
        th = np.empty(m)
        er = np.empty((3, m))
        tau_hold = np.zeros(m)
        ds_max = speed_limit * rw * dt
        limit_speed = False
        # per-cable work rows: [e, dt·L̇ (anchor side), ds, tension, drive step from the torque]
        e, e_dot, tens, drive_acc = work[0], work[1], work[3], work[4]
        coef_t = np.vstack([ea, ca_dt, -ca_dt])  # · [e, dt L̇, ds] = EA e + c_A ė
        coef_d = np.vstack([np.ones(m), dten, np.ones(m)])  # · [ds, t, drive] = step w/o friction
        y3 = np.empty((3, m))
        rows_t, rows_d = work[0:3], work[2:5]
        f_t = np.empty((m, 3))  # cable forces, one row per cable
        g43 = np.empty((4, 3))

        # ---------------- records
        rec_t = np.arange(n_samples, dtype=np.float64) * self.control_period
        rec_pos = np.empty((n_samples, 3))
        rec_quat = np.empty((n_samples, 4))
        rec_twist = np.empty((n_samples, 6))
        rec_q = np.empty((n_samples, m))
        rec_qd = np.empty((n_samples, m))
        rec_qm = np.full((n_samples, m), np.nan)
        rec_qdm = np.full((n_samples, m), np.nan)
        rec_t_true = np.empty((n_samples, m))
        rec_t_meas = np.full((n_samples, m), np.nan)
        rec_cmd = np.zeros((n_samples, m))
        rec_tau = np.zeros((n_samples, m))
        rec_mass = np.empty(n_samples)
        rec_com = np.empty((n_samples, 3))
        telemetry: dict[str, list[Any]] = {}

        q_start = (lens[0] - offset0) / rw  # arc = 0 before the first pulley update
        reset = getattr(controller, "reset", None)
        enc.reset(q_start)
        if callable(reset):
            reset(enc.angles(q_start))

        gz = -9.81
        ev_i = 0
        next_event = events[0] if events else math.inf
        report_every = max(1, n_samples // 100)
        inv_rw = 1.0 / rw
        inv_rw_dt = 1.0 / (rw * dt)

        rp_flat = rp.reshape(-1)
        om_flat = om.reshape(-1)
        wn3_x, wn3_y, wn3_z, wn3_xy = wn3[0], wn3[1], wn3[2], wn3[:2]
        er_xy = er[:2]
        u_t, tens_col = u.T, tens[:, None]
        lens0, lens1 = lens[0], lens[1]
        mul, sub, add, div = np.multiply, np.subtract, np.add, np.divide
        add_reduce, matmul = np.add.reduce, np.matmul
        hypot, arctan2, arccos, sqrt, sin, cos = (
            np.hypot,
            np.arctan2,
            np.arccos,
            np.sqrt,
            np.sin,
            np.cos,
        )
        maximum, minimum, greater = np.maximum, np.minimum, np.greater

        for n in range(n_steps + 1):
            if n * dt >= next_event - 1e-12:
                # payload event: conserve the spatial momentum of platform + picked payload
                old = body
                body = self.body_at(next_event)
                if body.mass > old.mass:
                    vx, vy, vz, wx, wy, wz = self._momentum_transfer(
                        old, body, (qw, qx, qy, qz), (vx, vy, vz, wx, wy, wz)
                    )
                (mass, cxp, cyp, czp, i00, i01, i02, i10, i11, i12, i20, i21, i22,
                 j00, j01, j02, j10, j11, j12, j20, j21, j22) = body_constants(body)  # fmt: skip
                ev_i += 1
                next_event = events[ev_i] if ev_i < len(events) else math.inf

            # ---- rotation matrix from the quaternion; anchors in Fb: bw = [bRp | p] [b ; 1]
            r00 = 1.0 - 2.0 * (qy * qy + qz * qz)
            r01 = 2.0 * (qx * qy - qw * qz)
            r02 = 2.0 * (qx * qz + qw * qy)
            r10 = 2.0 * (qx * qy + qw * qz)
            r11 = 1.0 - 2.0 * (qx * qx + qz * qz)
            r12 = 2.0 * (qy * qz - qw * qx)
            r20 = 2.0 * (qx * qz - qw * qy)
            r21 = 2.0 * (qy * qz + qw * qx)
            r22 = 1.0 - 2.0 * (qx * qx + qy * qy)
            rp_flat[:] = (r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz)
            matmul(rp, b1, out=bw)

            # ---- swivel pulleys: real exit points T and wrapped arcs, every pulley update
            if use_pulleys and n % n_pul == 0:
                sub(a_t, bw, out=wn3)
                if vertical:
                    hypot(wn3_x, wn3_y, out=hh)
                    div(wn3_xy, hh, out=er_xy)  # −e_r
                    vz_ = wn3_z  # −(B − A)·k
                else:
                    mul(k_t, wn3, out=f3)
                    add_reduce(f3, axis=0, out=tmp2)  # −(B − A)·k
                    mul(k_t, tmp2, out=f3)
                    sub(wn3, f3, out=er)
                    mul(er, er, out=f3)
                    add_reduce(f3, axis=0, out=hh)
                    sqrt(hh, out=hh)
                    div(er, hh, out=er)  # −e_r
                    vz_ = tmp2
                sub(hh, rho, out=bh)
                hypot(bh, vz_, out=dd)
                arctan2(vz_, bh, out=th)
                div(rho, dd, out=tmp)
                arccos(tmp, out=tmp)
                sub(tmp, th, out=th)  # θ_T
                # T = A + ρ (1 + cos θ) e_r + ρ sin θ k
                cos(th, out=tmp)
                add(tmp, 1.0, out=tmp)
                mul(tmp, rho, out=tmp)
                sin(th, out=tmp2)
                mul(tmp2, rho, out=tmp2)
                if vertical:
                    mul(er_xy, tmp, out=a_eff_xy)
                    sub(a_t_xy, a_eff_xy, out=a_eff_xy)
                    add(a_t_z, tmp2, out=a_eff_z)
                else:
                    mul(er, tmp, out=f3)
                    sub(a_t, f3, out=a_eff)
                    mul(k_t, tmp2, out=f3)
                    add(a_eff, f3, out=a_eff)
                # wrapped arc ρ β = ρ (π − θ); lens0 holds L0 − arc
                sub(np.pi, th, out=tmp)
                mul(tmp, rho, out=tmp)
                sub(arc, tmp, out=tmp2)
                add(lens0, tmp2, out=lens0)
                arc[:] = tmp

            # ---- straight span from the (real) exit point: length and unit vector u
            sub(a_eff, bw, out=wn3)
            mul(wn3, wn3, out=f3)
            add_reduce(f3, axis=0, out=length)
            sqrt(length, out=length)
            div(wn3, length, out=u)

            # ---- elongation and its change over a step: dt ė = −dt u · v_B − ds
            dwx, dwy, dwz = dt * wx, dt * wy, dt * wz
            om_flat[:] = (
                0.0, dwz, -dwy, dt * (wy * pz - wz * py) - dt * vx,
                -dwz, 0.0, dwx, dt * (wz * px - wx * pz) - dt * vy,
                dwy, -dwx, 0.0, dt * (wx * py - wy * px) - dt * vz,
            )  # fmt: skip
            matmul(om, bw1, out=vb)
            mul(vb, u, out=f3)
            add_reduce(f3, axis=0, out=e_dot)
            sub(length, lens0, out=e)
            # ---- unilateral Kelvin–Voigt tension
            mul(coef_t, rows_t, out=y3)
            add_reduce(y3, axis=0, out=tens)
            div(tens, lens1, out=tens)
            maximum(tens, 0.0, out=tens)
            greater(e, 0.0, out=slack)
            mul(tens, slack, out=tens)

            # ---- control instant: record, read the sensors, call the controller
            if n % n_ctrl == 0:
                k = n // n_ctrl
                t_now = k * self.control_period
                rec_pos[k] = px, py, pz
                rec_quat[k] = qw, qx, qy, qz
                rec_twist[k] = vx, vy, vz, wx, wy, wz
                q_true = rec_q[k]
                sub(lens0, offset0, out=q_true)
                q_true += arc
                q_true *= inv_rw
                mul(ds, inv_rw_dt, out=rec_qd[k])
                rec_t_true[k] = tens
                rec_mass[k] = mass
                rec_com[k] = cxp, cyp, czp
                if not open_loop:
                    assert controller is not None
                    q_meas, qd_meas = enc.read(q_true)
                    t_meas = dyn.read(tens)
                    rec_qm[k], rec_qdm[k], rec_t_meas[k] = q_meas, qd_meas, t_meas
                    for arr in (q_meas, qd_meas, t_meas):
                        arr.setflags(write=False)
                    cmd = as_torques(
                        controller(float(t_now), Measurements(q_meas, qd_meas, t_meas)), m
                    )
                    rec_cmd[k] = cmd
                    minimum(maximum(cmd, -peak), peak, out=tau_hold)
                    qd_true = rec_qd[k]
                    over = (np.abs(qd_true) >= speed_limit) & (tau_hold * qd_true > 0.0)
                    if over.any():
                        tau_hold[over] = 0.0
                    rec_tau[k] = tau_hold
                    # the speed clamp is needed only if a motor could reach the limit this period
                    reach = (
                        np.abs(qd_true)
                        + self.control_period * (np.abs(tau_hold) + 2.0 * rw * tens) / jd
                    )
                    limit_speed = bool(np.any(reach >= speed_limit))
                    mul(dtau, tau_hold, out=drive_acc)
                    tel = getattr(controller, "telemetry", None)
                    if tel:
                        for key, value in tel.items():
                            telemetry.setdefault(key, [None] * n_samples)[k] = np.array(value)
                if progress is not None and (k % report_every == 0 or k == n_samples - 1):
                    progress(k + 1, n_samples)
            if n == n_steps:
                break

            # ---- cable wrench: [Σ bw_i F_iᵀ ; Σ F_iᵀ] in one product
            mul(u_t, tens_col, out=f_t)
            matmul(bw1, f_t, out=g43)
            g = g43.tolist()
            fx, fy, fz = g[3]
            # moment about P = moment about O − p × F
            mx = g[1][2] - g[2][1] - (py * fz - pz * fy)
            my = g[2][0] - g[0][2] - (pz * fx - px * fz)
            mz = g[0][1] - g[1][0] - (px * fy - py * fx)

            # ---- drives (cable side), implicit Coulomb + viscous friction
            if open_loop:
                lens += ds
                ds[:] = ds_presc[n + 2] if n + 2 <= n_steps else 0.0
            else:
                mul(coef_d, rows_d, out=y3)
                add_reduce(y3, axis=0, out=tmp)  # step without friction
                maximum(tmp, -stick, out=tmp2)
                minimum(tmp2, stick, out=tmp2)
                sub(tmp, tmp2, out=tmp)
                mul(tmp, visc, out=ds)
                if limit_speed:
                    maximum(ds, -ds_max, out=ds)
                    minimum(ds, ds_max, out=ds)
                lens += ds

            # ---- platform: Newton–Euler about the composite centre of mass
            cx = r00 * cxp + r01 * cyp + r02 * czp
            cy = r10 * cxp + r11 * cyp + r12 * czp
            cz = r20 * cxp + r21 * cyp + r22 * czp
            mgx = mx - (cy * fz - cz * fy)
            mgy = my - (cz * fx - cx * fz)
            mgz = mz - (cx * fy - cy * fx)
            wbx = r00 * wx + r10 * wy + r20 * wz
            wby = r01 * wx + r11 * wy + r21 * wz
            wbz = r02 * wx + r12 * wy + r22 * wz
            hbx = i00 * wbx + i01 * wby + i02 * wbz
            hby = i10 * wbx + i11 * wby + i12 * wbz
            hbz = i20 * wbx + i21 * wby + i22 * wbz
            tbx = r00 * mgx + r10 * mgy + r20 * mgz - (wby * hbz - wbz * hby)
            tby = r01 * mgx + r11 * mgy + r21 * mgz - (wbz * hbx - wbx * hbz)
            tbz = r02 * mgx + r12 * mgy + r22 * mgz - (wbx * hby - wby * hbx)
            abx = j00 * tbx + j01 * tby + j02 * tbz
            aby = j10 * tbx + j11 * tby + j12 * tbz
            abz = j20 * tbx + j21 * tby + j22 * tbz
            ax_ = r00 * abx + r01 * aby + r02 * abz
            ay_ = r10 * abx + r11 * aby + r12 * abz
            az_ = r20 * abx + r21 * aby + r22 * abz
            wcx = wy * cz - wz * cy
            wcy = wz * cx - wx * cz
            wcz = wx * cy - wy * cx
            vx += dt * (fx / mass - (ay_ * cz - az_ * cy) - (wy * wcz - wz * wcy))
            vy += dt * (fy / mass - (az_ * cx - ax_ * cz) - (wz * wcx - wx * wcz))
            vz += dt * (fz / mass + gz - (ax_ * cy - ay_ * cx) - (wx * wcy - wy * wcx))
            wx += dt * ax_
            wy += dt * ay_
            wz += dt * az_
            px += dt * vx
            py += dt * vy
            pz += dt * vz
            wn = math.sqrt(wx * wx + wy * wy + wz * wz)
            if wn > 0.0:
                half = 0.5 * wn * dt
                sc = math.sin(half) / wn
                dw, dx, dy, dz = math.cos(half), sc * wx, sc * wy, sc * wz
                qw, qx, qy, qz = (
                    dw * qw - dx * qx - dy * qy - dz * qz,
                    dw * qx + dx * qw + dy * qz - dz * qy,
                    dw * qy - dx * qz + dy * qw + dz * qx,
                    dw * qz + dx * qy - dy * qx + dz * qw,
                )
                qn = 1.0 / math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
                qw, qx, qy, qz = qw * qn, qx * qn, qy * qn, qz * qn

        # ---------------- assemble the result
        rots = _quat_to_matrix(rec_quat)
        pose = np.concatenate([rec_pos, matrix_to_rpy(rots)], axis=1)
        desired = np.asarray(trajectory.sample(rec_t).pose, dtype=np.float64)
        geo = plant.cable_geometry(pose)
        tele_arrays = {k: _stack(v, n_samples) for k, v in telemetry.items()}
        metadata = {
            "robot": self.robot.name,
            "robot_source": self.robot.source,
            "trajectory": trajectory_name or type(trajectory).__name__,
            "controller": controller_name,
            "seed": self.seed,
            "dt": dt,
            "control_period": self.control_period,
            "physics_steps": n_steps,
            "pulleys": use_pulleys,
            "payloads": [
                {
                    "name": pl.name,
                    "mass": pl.mass,
                    "center_of_mass": [float(v) for v in pl.center_of_mass],
                    "attach_time": pl.attach_time,
                    "release_time": pl.release_time if math.isfinite(pl.release_time) else None,
                }
                for pl in self.payloads
            ],
            "integrator": "semi-implicit Euler, implicit drive friction",
        }
        return SimulationResult(
            time=rec_t,
            pose=pose,
            desired_pose=desired,
            twist=rec_twist,
            motor_angles=rec_q,
            motor_speeds=rec_qd,
            measured_motor_angles=rec_qm,
            measured_motor_speeds=rec_qdm,
            tensions=rec_t_true,
            measured_tensions=rec_t_meas,
            torque_commands=rec_cmd,
            torques=rec_tau,
            exit_points=geo.exit_points,
            carried_mass=rec_mass,
            center_of_mass=rec_com,
            telemetry=tele_arrays,
            metadata=metadata,
        )

    @staticmethod
    def _momentum_transfer(
        old: Body, new: Body, quat: tuple[float, float, float, float], twist: tuple[float, ...]
    ) -> tuple[float, float, float, float, float, float]:
        """Twist after picking a payload at rest: the spatial momentum about P is conserved."""
        from cablerobot.parallel.dynamics import spatial_inertia

        rot = _quat_to_matrix(np.array(quat))
        pose = np.concatenate([np.zeros(3), matrix_to_rpy(rot)])
        i_old = spatial_inertia(
            pose, mass=old.mass, center_of_mass=old.center_of_mass, inertia=old.inertia
        )
        i_new = spatial_inertia(
            pose, mass=new.mass, center_of_mass=new.center_of_mass, inertia=new.inertia
        )
        v = np.linalg.solve(i_new, i_old @ np.array(twist))
        a, b, c, d, e, f = (float(x) for x in v)
        return a, b, c, d, e, f


def _stack(values: list[Any], n: int) -> FloatArray:
    """Stack per-sample telemetry values, NaN where a sample has none."""
    first = next(v for v in values if v is not None)
    out = np.full((n, *np.shape(first)), np.nan)
    for i, v in enumerate(values):
        if v is not None:
            out[i] = v
    return out


def simulate(
    robot: ParallelRobot,
    trajectory: Trajectory,
    controller: Controller | None = None,
    *,
    payloads: Sequence[Payload] = (),
    pulleys: bool = True,
    dt: float = 1e-3,
    control_period: float = 1e-2,
    seed: int = 0,
    duration: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    controller_name: str | None = None,
    trajectory_name: str | None = None,
) -> SimulationResult:
    """One closed-loop simulation; see :class:`Simulator` and :meth:`Simulator.run`."""
    sim = Simulator(
        robot, payloads=payloads, pulleys=pulleys, dt=dt, control_period=control_period, seed=seed
    )
    return sim.run(
        trajectory,
        controller,
        duration=duration,
        progress=progress,
        controller_name=controller_name,
        trajectory_name=trajectory_name,
    )
