"""Reproduction of Bousbia et al., ICEE 2022 (the continuum study) with the project's models.

Three parts, each computed here from the models (nothing is copied from the paper; the paper's
values are printed beside ours):

1. **IKM / FKM check along a tip trajectory** (study's figures 3–5). The study's "motion study"
   (a finite-element model in SolidWorks) is replaced by the Cosserat rod
   (:mod:`~cablerobot.continuum.cosserat`: extensible, shearable, frictionless tendons) of the
   preset robot, driven along a tip trajectory by the cable tensions: cable 1 is pulled from 0 to
   ``T_max`` (planar bend towards cable 1), then its tension is shifted to cable 2 (the bending
   plane turns by 120°). The forward kinematic model (FKM) is constant curvature with the arc
   parameters the tensions give (``κ e^{iφ} = Σ T d e^{iβ} / EI``, s = L); the inverse model (IKM,
   eq. 2–4) is applied to the Cosserat tip points. Compared: tip positions (Cosserat vs FKM),
   bending angle θ and orientation angle φ (IKM vs FKM), cable lengths with the robot's disks
   (from the IKM arc vs from the FKM arc).
2. **Constant curvature vs Cosserat**: along the same trajectory (tendon loads only), for a pure
   tip moment (where they must agree to solver precision) and with a tip force, where constant
   curvature fails.
3. **Friction** (study's figure 7): cable 1 pulled from 0 to ``T_max`` and released back to 0,
   quasi-statically, with the robot's μ (stick and slip at every hole) and without friction; the
   Euclidean distance between the two tip trajectories at the same base tension.

``T_max`` is the tension that bends the frictionless robot by 180°: ``π EI / (L d)``.
"""

from __future__ import annotations

import base64
import html
import io
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cablerobot.continuum import cosserat, friction, kinematics
from cablerobot.continuum.robot import ContinuumRobot
from cablerobot.outputs import atomic_write_json, atomic_write_text, staged_directory
from cablerobot.robotfile import load_robot

#: The study's published values (Bousbia et al. 2022, section 5).
PAPER = {
    "position_max_mm": 0.4,
    "bending_angle_max": 0.01,
    "orientation_angle_max": 2.8e-3,
    "cable_length_max_mm": 0.2,
    "trajectory_max_difference_mm": 150.0,
}

#: Default robot of the reproduction.
PRESET = "bousbia-cdcr"
#: Points along each leg of the IKM/FKM trajectory.
TRAJECTORY_POINTS = 40
#: Quasi-static steps of each half (pull, release) of the friction cycle.
FRICTION_STEPS = 60
#: Tip forces of the tip-load study, in units of EI/L².
TIP_LOADS = (0.0, 0.1, 0.2, 0.3, 0.5)

#: Total progress units reported by :func:`run`.
PROGRESS_TOTAL = 2 * TRAJECTORY_POINTS + 12 + len(TIP_LOADS) + 2 * FRICTION_STEPS + 6


@dataclass(frozen=True)
class Figure:
    """One report figure: title, caption and PNG bytes."""

    title: str
    caption: str
    png: bytes


def _fkm_arcs(robot: ContinuumRobot, tensions: np.ndarray) -> kinematics.ArcParameters:
    """Constant-curvature arc of the (single-section) robot for base tensions ``(K, m)``."""
    kappa, phi = robot.frictionless_curvature(tensions)
    k, p = kappa[..., 0], phi[..., 0]
    s = np.full_like(k, robot.length)
    return kinematics.ArcParameters(k, k * s, p, s)


def _wrap(angle: np.ndarray) -> np.ndarray:
    out: np.ndarray = np.angle(np.exp(1j * angle))
    return out


def ikm_fkm_study(robot: ContinuumRobot, t_max: float, tick: Callable[[], None]) -> dict[str, Any]:
    """Part 1: Cosserat trajectory vs constant-curvature FKM, IKM vs FKM angles and lengths."""
    a = np.linspace(0.0, 1.0, TRAJECTORY_POINTS)
    pull = np.stack([a * t_max, 0 * a, 0 * a], axis=1)
    b = np.linspace(0.0, 1.0, TRAJECTORY_POINTS)[1:]
    shift = np.stack([(1 - b) * t_max, b * t_max, 0 * b], axis=1)
    tensions = np.vstack([pull, shift])
    tips, tendon_lengths = [], []
    guess = None
    rod = cosserat.rod_of(robot)
    steps = tuple(2 * s.units for s in robot.sections)
    for t in tensions:
        sol = cosserat.solve(rod, t, steps=steps, guess=guess)
        guess = sol.unknowns
        tips.append(sol.tip_position)
        tendon_lengths.append(sol.tendon_lengths)
        tick()
    tick()
    cos_tip = np.array(tips)
    fkm = _fkm_arcs(robot, tensions)
    fkm_tip = kinematics.arc_frame(fkm.kappa, fkm.phi, fkm.arc_length).position
    ikm = kinematics.inverse_point(cos_tip)
    n = robot.sections[0].units
    angles, radii = robot.cable_angles, robot.cable_radii
    l_fkm = kinematics.cable_lengths(
        fkm.kappa, fkm.phi, fkm.arc_length, radius=radii, angles=angles, disks=n
    )
    l_ikm = kinematics.cable_lengths(
        ikm.kappa, ikm.phi, ikm.arc_length, radius=radii, angles=angles, disks=n
    )
    l_cc_cont = kinematics.cable_lengths(
        fkm.kappa, fkm.phi, fkm.arc_length, radius=radii, angles=angles
    )
    pos_err = np.linalg.norm(cos_tip - fkm_tip, axis=1)
    bent = fkm.theta > 1e-3  # φ is undefined at the straight pose
    theta_err = np.abs(ikm.theta - fkm.theta)
    phi_err = np.where(bent, np.abs(_wrap(ikm.phi - fkm.phi)), 0.0)
    len_err = np.abs(l_ikm - l_fkm)
    tendon_err = np.abs(np.array(tendon_lengths) - l_cc_cont)
    return {
        "tensions": tensions,
        "cosserat_tip": cos_tip,
        "fkm_tip": fkm_tip,
        "fkm": fkm,
        "ikm": ikm,
        "l_fkm": l_fkm,
        "l_ikm": l_ikm,
        "pos_err": pos_err,
        "theta_err": theta_err,
        "phi_err": phi_err,
        "len_err": len_err,
        "metrics": {
            "position_max_mm": float(pos_err.max() * 1e3),
            "bending_angle_max": float(theta_err.max()),
            "orientation_angle_max": float(phi_err.max()),
            "cable_length_max_mm": float(len_err.max() * 1e3),
            "cosserat_tendon_length_vs_cc_max_mm": float(tendon_err.max() * 1e3),
            "trajectory_points": len(tensions),
            "max_tension_N": float(t_max),
        },
    }


def cc_cosserat_study(
    robot: ContinuumRobot, t_max: float, trajectory_error: np.ndarray, tick: Callable[[], None]
) -> dict[str, Any]:
    """Part 2: pure tip moment (agreement), tip force (failure of constant curvature)."""
    rod = cosserat.rod_of(robot)
    ei, length = robot.rod.bending_stiffness, robot.length
    steps = tuple(2 * s.units for s in robot.sections)
    fine_steps = tuple(8 * s.units for s in robot.sections)
    moments = np.linspace(0.0, math.pi * ei / length, 12)
    moment_err = []
    for m in moments:
        sol = cosserat.solve(
            rod, np.zeros(robot.num_cables), tip_moment=[0.0, m, 0.0], steps=fine_steps
        )
        cc = kinematics.arc_frame(m / ei, 0.0, length)
        moment_err.append(
            max(
                float(np.linalg.norm(sol.tip_position - cc.position)),
                float(np.abs(sol.tip_rotation - cc.rotation).max()) * length,
            )
        )
        tick()
    half = np.array([0.5 * t_max, 0.0, 0.0])
    cc_arc = _fkm_arcs(robot, half[None])
    cc_tip = kinematics.arc_frame(cc_arc.kappa, cc_arc.phi, cc_arc.arc_length).position[0]
    load_err, shapes = [], []
    for f in TIP_LOADS:
        force = np.array([0.0, 0.0, -f * ei / length**2])
        sol = cosserat.solve(rod, half, tip_force=force, steps=steps)
        load_err.append(float(np.linalg.norm(sol.tip_position - cc_tip)))
        shapes.append(sol.positions)
        tick()
    cc_shape = kinematics.arc_points(cc_arc.kappa[0], cc_arc.phi[0], length, 60)
    return {
        "moments": moments,
        "moment_err": np.array(moment_err),
        "load_err": np.array(load_err),
        "shapes": shapes,
        "cc_shape": cc_shape,
        "metrics": {
            "tip_max_mm": float(trajectory_error.max() * 1e3),
            "pure_moment_tip_max_mm": float(max(moment_err) * 1e3),
            "tip_load_error_percent_of_length": {
                f"{f:g} EI/L^2 ({f * ei / length**2:.4g} N)": 100.0 * e / length
                for f, e in zip(TIP_LOADS, load_err, strict=True)
            },
            "tip_load_tension_N": float(half[0]),
        },
    }


def friction_study(robot: ContinuumRobot, t_max: float, tick: Callable[[], None]) -> dict[str, Any]:
    """Part 3: frictionless vs friction tip trajectory over a pull-release cycle of cable 1."""
    up = np.linspace(0.0, t_max, FRICTION_STEPS + 1)
    cycle = np.concatenate([up, up[-2::-1]])
    tensions = np.stack([cycle, 0 * cycle, 0 * cycle], axis=1)
    mu = robot.friction_coefficient
    path = friction.quasi_static_path(robot, tensions, friction_coefficient=mu)
    for _ in range(2 * FRICTION_STEPS):
        tick()
    free = friction.solve_statics(robot, tensions, motion=1.0, friction_coefficient=0.0)
    diff = np.linalg.norm(path.tip_position - free.tip_position, axis=1)
    top = np.array([[t_max, 0.0, 0.0]])
    pulling = friction.solve_statics(robot, top, motion=1.0, friction_coefficient=mu)
    tick()
    k_up = FRICTION_STEPS
    k_half = FRICTION_STEPS // 2
    # the unloading branch starts at the turning point shared with loading: leave it out
    loading, unloading = diff[: k_up + 1], diff[k_up + 1 :]
    # hysteresis: tip distance between loading and unloading at the same tension
    hyst = np.linalg.norm(path.tip_position[: k_up + 1] - path.tip_position[k_up:][::-1], axis=1)
    return {
        "tensions": tensions,
        "path": path,
        "free": free,
        "diff": diff,
        "half": k_half,
        "metrics": {
            "trajectory_max_difference_mm": float(diff.max() * 1e3),
            "loading_max_difference_mm": float(loading.max() * 1e3),
            "unloading_max_difference_mm": float(unloading.max() * 1e3),
            "hysteresis_max_mm": float(hyst.max() * 1e3),
            "friction_coefficient": float(mu),
            "max_tension_N": float(t_max),
            "tip_bending_deg_at_max_tension": {
                "frictionless": math.degrees(float(free.theta[k_up].sum())),
                "pulling": math.degrees(float(pulling.theta.sum())),
            },
            "tip_bending_deg_at_half_tension": {
                "frictionless": math.degrees(float(free.theta[k_half].sum())),
                "loading": math.degrees(float(path.theta[k_half].sum())),
                "unloading": math.degrees(float(path.theta[2 * k_up - k_half].sum())),
            },
        },
    }


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    return buf.getvalue()


def _figures(
    robot: ContinuumRobot, one: dict[str, Any], two: dict[str, Any], three: dict[str, Any]
) -> list[Figure]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figs: list[Figure] = []
    mm = 1e3
    # Figure 1: trajectory
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    c, f = one["cosserat_tip"] * mm, one["fkm_tip"] * mm
    ax[0].plot(c[:, 0], c[:, 2], "o", ms=3, label="Cosserat rod (motion study)")
    ax[0].plot(f[:, 0], f[:, 2], "-", label="constant-curvature FKM")
    ax[0].set_xlabel("x (mm)")
    ax[0].set_ylabel("z (mm)")
    ax[0].axis("equal")
    ax[0].legend()
    ax[1].plot(one["pos_err"] * mm)
    ax[1].set_xlabel("trajectory point")
    ax[1].set_ylabel("Euclidean error (mm)")
    figs.append(
        Figure(
            "Tip trajectory: Cosserat rod vs constant-curvature forward model (study's fig. 3)",
            "Cable 1 pulled to T_max, then its tension shifted to cable 2. The error is the axial "
            "and shear compliance the inextensible constant-curvature model ignores.",
            _png(fig),
        )
    )
    plt.close(fig)
    # Figure 2: angles
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].plot(one["fkm"].theta, label="θ FKM")
    ax[0].plot(one["ikm"].theta, "--", label="θ IKM")
    ax[0].plot(one["fkm"].phi, label="φ FKM")
    ax[0].plot(one["ikm"].phi, "--", label="φ IKM")
    ax[0].set_xlabel("trajectory point")
    ax[0].set_ylabel("angle (rad)")
    ax[0].legend()
    ax[1].semilogy(one["theta_err"] + 1e-18, label="|Δθ|")
    ax[1].semilogy(one["phi_err"] + 1e-18, label="|Δφ|")
    ax[1].set_xlabel("trajectory point")
    ax[1].set_ylabel("absolute error (rad)")
    ax[1].legend()
    figs.append(
        Figure(
            "Bending angle θ and orientation angle φ: IKM vs FKM (study's fig. 4)",
            "IKM (eq. 2–4) applied to the Cosserat tip points; FKM from the tensions.",
            _png(fig),
        )
    )
    plt.close(fig)
    # Figure 3: cable lengths
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for i in range(robot.num_cables):
        ax[0].plot(one["l_fkm"][:, i] * mm, label=f"cable {robot.cables[i].name} FKM")
        ax[0].plot(one["l_ikm"][:, i] * mm, "--", label=f"cable {robot.cables[i].name} IKM")
    ax[0].set_xlabel("trajectory point")
    ax[0].set_ylabel("cable length (mm)")
    ax[0].legend(fontsize=7)
    ax[1].plot(one["len_err"] * mm)
    ax[1].set_xlabel("trajectory point")
    ax[1].set_ylabel("|Δl| (mm)")
    figs.append(
        Figure(
            "Cable lengths with the robot's disks: IKM vs FKM (study's fig. 5)",
            f"Discrete-disk routing, {robot.sections[0].units} units.",
            _png(fig),
        )
    )
    plt.close(fig)
    # Figure 4: CC vs Cosserat
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].semilogy(two["moments"], np.asarray(two["moment_err"]) * mm + 1e-16, "o-")
    ax[0].set_xlabel("tip moment (N·m)")
    ax[0].set_ylabel("|Cosserat − CC| tip (mm)")
    ax[0].set_title("pure tip moment")
    cc = two["cc_shape"] * mm
    ax[1].plot(cc[:, 0], cc[:, 2], "k--", label="constant curvature")
    ei_l2 = robot.rod.bending_stiffness / robot.length**2
    for f, shape in zip(TIP_LOADS, two["shapes"], strict=True):
        ax[1].plot(shape[:, 0] * mm, shape[:, 2] * mm, label=f"Cosserat, F = {f * ei_l2:.3g} N")
    ax[1].set_xlabel("x (mm)")
    ax[1].set_ylabel("z (mm)")
    ax[1].axis("equal")
    ax[1].legend(fontsize=7)
    ax[1].set_title("tendon pull + downward tip force")
    figs.append(
        Figure(
            "Constant curvature vs Cosserat rod",
            "Left: a pure tip moment, where constant curvature is exact (solver precision). "
            "Right: the same pull with a tip force, which constant curvature ignores.",
            _png(fig),
        )
    )
    plt.close(fig)
    # Figure 5: friction trajectory
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    k_up = FRICTION_STEPS
    fr, fp = three["free"].tip_position * mm, three["path"].tip_position * mm
    ax[0].plot(fr[: k_up + 1, 0], fr[: k_up + 1, 2], "k-", label="frictionless")
    ax[0].plot(fp[: k_up + 1, 0], fp[: k_up + 1, 2], "-", label="friction, pulling")
    ax[0].plot(fp[k_up:, 0], fp[k_up:, 2], "--", label="friction, releasing")
    ax[0].set_xlabel("x (mm)")
    ax[0].set_ylabel("z (mm)")
    ax[0].axis("equal")
    ax[0].legend()
    t = three["tensions"][:, 0]
    ax[1].plot(t[: k_up + 1], three["diff"][: k_up + 1] * mm, label="pulling")
    ax[1].plot(t[k_up:], three["diff"][k_up:] * mm, "--", label="releasing")
    ax[1].set_xlabel("base tension of cable 1 (N)")
    ax[1].set_ylabel("Euclidean difference (mm)")
    ax[1].legend()
    figs.append(
        Figure(
            "Reachable tip trajectory with and without friction (study's fig. 7)",
            f"Cable 1 pulled from 0 to {t.max():.3g} N and released, μ = "
            f"{robot.friction_coefficient:g}, quasi-static with stick and slip at each hole.",
            _png(fig),
        )
    )
    plt.close(fig)
    # Figure 6: per-unit curvature and shapes at half the largest tension
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    units = np.arange(1, robot.num_units + 1)
    kh = three["half"]
    path, free = three["path"], three["free"]
    for name, kappa, pts in (
        ("frictionless", free.kappa[kh], free.backbone()[kh]),
        ("friction, loading", path.kappa[kh], path.backbone()[kh]),
        (
            "friction, unloading",
            path.kappa[2 * FRICTION_STEPS - kh],
            path.backbone()[2 * FRICTION_STEPS - kh],
        ),
    ):
        ax[0].plot(units, kappa, "o-", ms=3, label=name)
        ax[1].plot(pts[:, 0] * mm, pts[:, 2] * mm, label=name)
    ax[0].set_xlabel("unit (from the base)")
    ax[0].set_ylabel("curvature κ_k (1/m)")
    ax[0].legend()
    ax[1].set_xlabel("x (mm)")
    ax[1].set_ylabel("z (mm)")
    ax[1].axis("equal")
    ax[1].legend()
    figs.append(
        Figure(
            "Per-unit curvature and backbone at half the largest tension",
            "With friction each unit bends as its own arc: the section has variable curvature; "
            "on the way back (unloading) the cable sticks and the distal units keep more tension.",
            _png(fig),
        )
    )
    plt.close(fig)
    return figs


def _fmt(value: float) -> str:
    return f"{value:.3g}"


def _report(
    robot: ContinuumRobot, metrics: dict[str, Any], figures: list[Figure], elapsed: float
) -> str:
    ik = metrics["ikm_fkm"]
    fr = metrics["friction"]
    cc = metrics["cc_vs_cosserat"]
    rows = [
        ("Tip position, motion study vs FKM (mm)", ik["position_max_mm"], PAPER["position_max_mm"]),
        ("Bending angle θ, IKM vs FKM (rad)", ik["bending_angle_max"], PAPER["bending_angle_max"]),
        (
            "Orientation angle φ, IKM vs FKM (rad)",
            ik["orientation_angle_max"],
            PAPER["orientation_angle_max"],
        ),
        ("Cable length, IKM vs FKM (mm)", ik["cable_length_max_mm"], PAPER["cable_length_max_mm"]),
        (
            "Friction vs frictionless trajectory, max Euclidean difference (mm)",
            fr["trajectory_max_difference_mm"],
            PAPER["trajectory_max_difference_mm"],
        ),
    ]
    table = "\n".join(
        f"<tr><td>{html.escape(name)}</td><td>{_fmt(ours)}</td><td>&lt; {_fmt(paper)}</td></tr>"
        for name, ours, paper in rows
    )
    loads = "".join(
        f"<li>tip force {html.escape(k)}: {_fmt(v)} % of the length</li>"
        for k, v in cc["tip_load_error_percent_of_length"].items()
    )
    figs = "\n".join(
        f"<figure><h3>{html.escape(f.title)}</h3><img alt='{html.escape(f.title)}' "
        f"src='data:image/png;base64,{base64.b64encode(f.png).decode('ascii')}'>"
        f"<figcaption>{html.escape(f.caption)}</figcaption></figure>"
        for f in figures
    )
    bend = fr["tip_bending_deg_at_max_tension"]
    half = fr["tip_bending_deg_at_half_tension"]
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>cablerobot — continuum study reproduced</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.45}}
table{{border-collapse:collapse}}td,th{{border:1px solid #aaa;padding:4px 8px}}
img{{max-width:100%}}figure{{margin:2em 0}}code{{background:#f3f3f3}}</style></head><body>
<h1>Bousbia et al., ICEE 2022 — cable-driven continuum robot, reproduced</h1>
<p>Robot <code>{html.escape(robot.name)}</code> ({html.escape(robot.source)}):
{robot.num_units} units, length {robot.length:g} m, EI = {robot.rod.bending_stiffness:.4g} N·m²,
cables at {robot.cables[0].radius * 1e3:g} mm, μ = {robot.friction_coefficient:g}. The study gives
no dimensions; these are the preset's (see its comments). The study's finite-element "motion study"
is replaced by a Cosserat-rod model (Rucker &amp; Webster 2011). Every number below was computed
by this run ({elapsed:.1f} s).</p>
<h2>Results</h2>
<table><tr><th>quantity (maximum over the trajectory)</th><th>ours</th><th>paper</th></tr>
{table}</table>
<h2>Constant curvature vs Cosserat rod</h2>
<ul><li>tendon loads only, along the trajectory: {_fmt(cc["tip_max_mm"])} mm (axial and shear
compliance; the study's FEM vs CC: &lt; 0.4 mm)</li>
<li>pure tip moment on the rod: {_fmt(cc["pure_moment_tip_max_mm"])} mm (solver precision)</li>
<li>cable {robot.cables[0].name} at {_fmt(cc["tip_load_tension_N"])} N plus a downward tip force:
<ul>{loads}</ul></li>
<li>Cosserat tendon path lengths vs constant-curvature continuous-routing lengths:
{_fmt(ik["cosserat_tendon_length_vs_cc_max_mm"])} mm</li></ul>
<p>The position and cable-length differences are the rod's axial compliance under the pull, which
the inextensible constant-curvature model ignores: T_max L / EA =
{_fmt(ik["max_tension_N"] * robot.length / robot.rod.axial_stiffness * 1e3)} mm.</p>
<h2>Friction</h2>
<p>At the largest tension ({_fmt(fr["max_tension_N"])} N) the tip bends by
{_fmt(bend["frictionless"])}° without friction and {_fmt(bend["pulling"])}° with friction
(pulling); at half that tension {_fmt(half["frictionless"])}° without friction,
{_fmt(half["loading"])}° loading and {_fmt(half["unloading"])}° unloading. Largest trajectory difference while pulling
{_fmt(fr["loading_max_difference_mm"])} mm, while releasing (after the turning point)
{_fmt(fr["unloading_max_difference_mm"])} mm;
hysteresis (loading vs unloading tip at the same tension) up to {_fmt(fr["hysteresis_max_mm"])} mm.</p>
{figs}
</body></html>
"""


def run(
    out: str | Path,
    *,
    robot: ContinuumRobot | None = None,
    progress: Callable[[int], None] | None = None,
) -> dict[str, Any]:
    """Run the whole reproduction and write ``out/report.html`` and ``out/metrics.json``.

    Parameters
    ----------
    out : str or Path
        Output folder (written whole or not at all).
    robot : ContinuumRobot, optional
        Default the ``bousbia-cdcr`` preset (single section).
    progress : callable, optional
        Called with the number of progress units done since the last call
        (:data:`PROGRESS_TOTAL` in all).

    Returns
    -------
    dict
        The metrics written to ``metrics.json``.
    """
    start = time.perf_counter()
    r = robot if robot is not None else load_robot(PRESET)
    if not isinstance(r, ContinuumRobot) or len(r.sections) != 1:
        raise ValueError("the continuum reproduction needs a single-section continuum robot")

    def tick() -> None:
        if progress is not None:
            progress(1)

    t_max = math.pi * r.rod.bending_stiffness / (r.length * float(r.cable_radii[0]))
    one = ikm_fkm_study(r, t_max, tick)
    two = cc_cosserat_study(r, t_max, one["pos_err"], tick)
    three = friction_study(r, t_max, tick)
    figures = _figures(r, one, two, three)
    for _ in range(5):
        tick()
    elapsed = time.perf_counter() - start
    metrics = {
        "study": "Bousbia et al., ICEE 2022 (cable-driven continuum robot)",
        "robot": r.name,
        "ikm_fkm": one["metrics"],
        "cc_vs_cosserat": two["metrics"],
        "friction": three["metrics"],
        "paper": PAPER,
        "elapsed_s": elapsed,
    }
    with staged_directory(out) as stage:
        atomic_write_json(stage / "metrics.json", metrics)
        atomic_write_text(stage / "report.html", _report(r, metrics, figures, elapsed))
    return metrics
