"""The CAROCA study (Picard et al., ASME IDETC 2018, DETC2018-85304) reproduced in simulation.

What is run (:func:`study_runs`), on the ``caroca`` preset, with the plant's swivel pulleys on and the
controllers' model without them (fixed exit points), like the real robot:

- PD, PDFF, PDFFRT and PDFF+ with 366 kg (the platform MP), 488 kg (MP + M1) and 615 kg (MP + M2)
  on the 60 s test trajectory ``caroca-test`` (12 runs);
- the rotation test ``caroca-rotation`` (15° about x, then y, then z, then 10° about all three; MP
  alone, PDFFRT), as in the study's Fig. 10;
- the sudden drop of M2 (MP + M2 held still at C = (0, 0, 1.3) m, M2 released at 2 s; PDFFRT), as
  in Fig. 11;
- beyond the study, PDFFRT on a pulley-aware model
  (:class:`~cablerobot.parallel.control.controllers.PulleyAwarePDFFRTController`) at 615 kg, with
  the plant and seed of PDFFRT-615, to separate the controllers from the fixed-exit model's error.

The payloads are steel plates held flat under the platform (the study's magnets), so M1 and M2 move
the centre of mass down. Every run has its own fixed seed (sensor calibration errors and noise).

What is measured (:func:`analyse_run`), every control period:

- the pose error against the simulator's *true* pose, and as the study measured it: the
  fixed-exit-point forward geometric model (eq. 13) solved from the encoder lengths
  ``l_zero + (R / r) q``;
- the study's payload estimate (PDFFRT's own, eq. 17 with ``W`` at the desired pose, fixed exit
  points) and, beyond the study, the same filtered estimator fed with the pulley-aware ``W'`` at
  the pose of the pulley-aware forward geometric model (also from the encoders), plus the full 3-D
  centre of mass by least squares over the run (:func:`~cablerobot.parallel.control.estimation.estimate_payload_full`);
- the pulleys' kinematic error: the pulley-aware minus the fixed-exit forward geometric model, both
  solved from the same encoder readings;
- why the fixed-exit estimate is low: the ratio ``Σ t_i û_iz / Σ t_i u_iz`` of the vertical
  tension resultant seen through the model's cable directions ``û`` to the true one, with the true
  tensions and the true pose — a purely geometric number.

:func:`reproduce` runs everything in a process pool, and writes ``report.html`` (self-contained:
figures embedded as base64 PNG) and ``metrics.json``. The paper's numbers printed beside ours are
the published values of REFERENCE §3 (:data:`PAPER`); every reproduced number comes from the runs.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cablerobot.errors import CableRobotError
from cablerobot.outputs import atomic_write_json, atomic_write_text, staged_directory
from cablerobot.parallel.control.controllers import make_controller
from cablerobot.parallel.control.estimation import (
    estimate_payload_full,
    estimate_payload_study,
)
from cablerobot.parallel.control.pulleys import Pulleys, pulley_forward_geometry
from cablerobot.spatial import FloatArray, rpy_to_matrix

#: The study's published numbers (Picard 2018; REFERENCE §3), printed beside the reproduced ones.
PAPER: dict[str, Any] = {
    "table1": {
        366.0: {"mean_kg": 346.8, "error_pct": 5.0, "std_kg": 2.8},
        488.0: {"mean_kg": 466.3, "error_pct": 4.0, "std_kg": 4.3},
        615.0: {"mean_kg": 587.0, "error_pct": 5.0, "std_kg": 6.2},
    },
    "pd_z_rms_615_mm": 60.0,
    "pdff_reduction_615_pct": 58.0,
    "pdffrt_reduction_615_pct": 91.0,
    "pdffrt_z_max_mm": 5.0,
    "xy_max_mm": 10.0,
    "xy_max_feedforward_mm": 5.0,
    "rotation_std_kg": 1.1,
    "drop_settle_s": 2.0,
}

#: Total masses of the study (kg): MP, MP + M1, MP + M2.
MASSES = (366.0, 488.0, 615.0)
#: Controllers of the study, in the order of its figures.
CONTROLLER_NAMES = ("PD", "PDFF", "PDFFRT", "PDFF+")
#: Where M2 is dropped: held still at C, released at this time (s), run this long (s).
DROP_POSE = np.array([0.0, 0.0, 1.3, 0.0, 0.0, 0.0])
DROP_RELEASE = 2.0
DROP_DURATION = 6.0
#: Key of the run beyond the study: PDFFRT on the pulley-aware model, 615 kg, PDFFRT-615's seed.
BEYOND_KEY = "PDFFRT-pulleys-615"
#: Samples (control periods) between two forward-geometry solves in the analysis.
FGM_STRIDE = 5


class StudyError(CableRobotError):
    """The study cannot be run as asked."""


@dataclass(frozen=True)
class RunSpec:
    """One simulation of the study.

    Attributes
    ----------
    key : str
        Unique label, e.g. ``"PDFFRT-615"``, ``"rotation"``, ``"drop"``.
    kind : str
        ``"trajectory"``, ``"rotation"`` or ``"drop"``.
    controller : str
        ``PD``, ``PDFF``, ``PDFFRT`` or ``PDFF+``.
    total_mass : float
        Mass carried at t = 0 (kg): 366, 488 or 615.
    duration : float or None
        Simulated time (s); None: the whole trajectory.
    seed : int
        Seed of the sensors' random draws.
    """

    key: str
    kind: str
    controller: str
    total_mass: float
    duration: float | None
    seed: int


def study_runs(duration: float | None = None) -> list[RunSpec]:
    """The study's runs: 4 controllers × 3 masses on ``caroca-test``, the rotation test, the drop.

    Parameters
    ----------
    duration : float, optional
        Shorten every run to this many seconds (tests); default the full scenarios.
    """
    runs = [
        RunSpec(f"{c}-{m:.0f}", "trajectory", c, m, duration, 100 + 10 * i + j)
        for j, c in enumerate(CONTROLLER_NAMES)
        for i, m in enumerate(MASSES)
    ]
    runs.append(RunSpec(BEYOND_KEY, "trajectory", "PDFFRT-pulleys", 615.0, duration, 122))
    runs.append(RunSpec("rotation", "rotation", "PDFFRT", 366.0, duration, 200))
    drop = (
        DROP_DURATION if duration is None else min(DROP_DURATION, max(duration, DROP_RELEASE + 1.0))
    )
    runs.append(RunSpec("drop", "drop", "PDFFRT", 615.0, drop, 300))
    return runs


def _payloads(robot: Any, total_mass: float, release_time: float | None) -> list[Any]:
    """M1 or M2 (the study's plates, :func:`~cablerobot.parallel.simulation.study_plate`)."""
    from cablerobot.parallel.simulation import study_plate

    extra = total_mass - 366.0
    if extra <= 1e-9:
        return []
    name = "M1" if abs(extra - 122.0) < 1e-6 else "M2" if abs(extra - 249.0) < 1e-6 else "load"
    release = math.inf if release_time is None else release_time
    return [study_plate(robot, extra, name=name, release_time=release)]


def _trajectory(kind: str) -> Any:
    from cablerobot.trajectory import Trajectory, hold, load_trajectory

    if kind == "trajectory":
        return load_trajectory("caroca-test")
    if kind == "rotation":
        return load_trajectory("caroca-rotation")
    return Trajectory("hold-at-C", (hold(DROP_POSE, DROP_DURATION),), {"C": DROP_POSE[:3]})


def _causal_low_pass(x: FloatArray, alpha: float) -> FloatArray:
    """First-order low-pass ``y_k = y_{k−1} + α (x_k − y_{k−1})``, ``y_0 = x_0`` (NaN-free input)."""
    out = np.empty_like(x)
    y = float(x[0]) if x.size else 0.0
    for k, value in enumerate(x.tolist()):
        y += alpha * (value - y)
        out[k] = y
    return out


def settle_time(t: FloatArray, estimate: FloatArray, release: float, target: float) -> float | None:
    """Time after ``release`` (s) from which ``estimate`` stays within 2 % of ``target``.

    Returns None when the estimate is still outside the band at the end of the record.
    """
    after = t >= release
    inside = np.abs(estimate - target) <= 0.02 * abs(target)
    outside = np.nonzero(after & ~inside)[0]
    if outside.size == 0:
        return 0.0
    last = int(outside[-1])
    if last == t.size - 1:
        return None
    return float(t[last + 1] - release)


def analyse_run(spec: RunSpec, result: Any, robot: Any) -> dict[str, Any]:
    """Errors, estimates and their time series for one simulation (see the module notes).

    Parameters
    ----------
    spec : RunSpec
    result : SimulationResult
        The simulator's record.
    robot : ParallelRobot
        The controllers' model (fixed exit points) with its ``pulleys`` and ``control`` sections.

    Returns
    -------
    dict
        ``metrics`` (floats, JSON-ready) and ``series`` (arrays for the figures).
    """
    from cablerobot.parallel.forward import forward_geometry
    from cablerobot.parallel.simulation import Plant

    gains = robot.control
    k = gains.transmission
    t = np.asarray(result.time)
    desired = np.asarray(result.desired_pose)
    true_err = np.asarray(result.pose) - desired
    q = np.asarray(result.measured_motor_angles)
    meas_t = np.asarray(result.measured_tensions)
    x0 = desired[0]
    idx = np.arange(0, t.size, FGM_STRIDE)
    # Study's error measure: fixed-exit forward geometric model from the encoder lengths (eq. 13).
    l_zero = robot.cable_lengths(x0)
    fgm = forward_geometry(
        robot.exit_points,
        robot.anchor_points,
        l_zero + k * q[idx],
        x0,
        chain=True,
        residual_tolerance=1.0,
    )
    study_err = fgm - desired[idx]
    # Pulley-aware forward geometry (encoders) and estimator.
    plant = Plant.from_robot(robot, pulleys=True)
    assert plant.pulleys is not None
    pulleys = Pulleys(
        swivel_points=np.asarray(plant.exit_points),
        swivel_axes=-np.asarray(plant.pulleys.axes),
        radii=np.asarray(plant.pulleys.radius),
    )
    homed = plant.cable_geometry(x0).lengths
    aware_pose = pulley_forward_geometry(
        pulleys, robot.anchor_points, homed + k * q[idx], fgm, max_iterations=50
    )
    w_aware = plant.cable_geometry(aware_pose).wrench_matrix
    raw_aware = estimate_payload_study(w_aware, meas_t[idx]).mass
    alpha = 1.0 - math.exp(-gains.period * FGM_STRIDE / gains.estimator_time_constant)
    aware_mass = _causal_low_pass(np.asarray(raw_aware, dtype=float), alpha)
    # Why the fixed-exit estimate is low: model directions vs true directions, true tensions.
    true_t = np.asarray(result.tensions)[idx]
    u_model = robot.inverse_geometry(np.asarray(result.pose)[idx]).unit_vectors[..., 2]
    u_true = plant.cable_geometry(np.asarray(result.pose)[idx]).unit_vectors[..., 2]
    geometric_ratio = np.sum(true_t * u_model, axis=1) / np.sum(true_t * u_true, axis=1)

    carried = np.asarray(result.carried_mass)
    metrics: dict[str, Any] = {
        "key": spec.key,
        "kind": spec.kind,
        "controller": spec.controller,
        "total_mass_kg": spec.total_mass,
        "seed": spec.seed,
        "duration_s": float(t[-1]),
        "z_rms_mm": float(np.sqrt(np.mean(true_err[:, 2] ** 2)) * 1e3),
        "z_max_mm": float(np.max(np.abs(true_err[:, 2])) * 1e3),
        "z_std_mm": float(np.std(true_err[:, 2]) * 1e3),
        "x_max_mm": float(np.max(np.abs(true_err[:, 0])) * 1e3),
        "y_max_mm": float(np.max(np.abs(true_err[:, 1])) * 1e3),
        "xy_max_mm": float(np.max(np.abs(true_err[:, :2])) * 1e3),
        "orientation_max_mrad": float(np.max(np.abs(true_err[:, 3:])) * 1e3),
        "study_z_rms_mm": float(np.sqrt(np.mean(study_err[:, 2] ** 2)) * 1e3),
        "study_z_max_mm": float(np.max(np.abs(study_err[:, 2])) * 1e3),
        "study_z_std_mm": float(np.std(study_err[:, 2]) * 1e3),
        "study_xy_max_mm": float(np.max(np.abs(study_err[:, :2])) * 1e3),
        "tension_min_n": float(np.min(result.tensions)),
        "tension_max_n": float(np.max(result.tensions)),
        "torque_peak_nm": float(np.max(np.abs(result.torques))),
        "mass_estimate_mean_kg": None,
        "mass_estimate_std_kg": None,
        "pulley_aware_mass_mean_kg": float(np.mean(aware_mass)),
        "pulley_aware_mass_std_kg": float(np.std(aware_mass)),
        "geometric_ratio_mean": float(np.mean(geometric_ratio)),
        "kinematic_z_max_mm": float(np.max(np.abs(aware_pose[:, 2] - fgm[:, 2])) * 1e3),
        "kinematic_xy_max_mm": float(np.max(np.abs(aware_pose[:, :2] - fgm[:, :2])) * 1e3),
    }
    series: dict[str, Any] = {
        "t": t,
        "z_err_mm": true_err[:, 2] * 1e3,
        "x_err_mm": true_err[:, 0] * 1e3,
        "y_err_mm": true_err[:, 1] * 1e3,
        "t_fgm": t[idx],
        "z_err_study_mm": study_err[:, 2] * 1e3,
        "z_kinematic_mm": (aware_pose[:, 2] - fgm[:, 2]) * 1e3,
        "aware_mass": aware_mass,
        "geometric_ratio": geometric_ratio,
        "carried_mass": carried,
        "desired_rpy_deg": np.degrees(desired[:, 3:]),
    }
    tel = result.telemetry
    for name in ("tau_pd", "tau_ff"):
        if name in tel:
            series[f"{name}_1"] = np.asarray(tel[name], dtype=float)[:, 0]
    if "mass_estimate" in tel:
        est = np.asarray(tel["mass_estimate"], dtype=float)
        series["mass_estimate"] = est
        series["mass_raw"] = np.asarray(tel["mass_raw"], dtype=float)
        metrics["mass_estimate_mean_kg"] = float(np.nanmean(est))
        metrics["mass_estimate_std_kg"] = float(np.nanstd(est))
        metrics["mass_estimate_error_pct"] = float(
            (np.nanmean(est) / spec.total_mass - 1.0) * 100.0
        )
        metrics["pulley_aware_error_pct"] = float(
            (np.mean(aware_mass) / spec.total_mass - 1.0) * 100.0
        )
    if spec.kind == "rotation":
        rot = rpy_to_matrix(aware_pose[:, 3:])
        full = estimate_payload_full(w_aware, meas_t[idx], rot)
        metrics["com_estimate_m"] = [
            None if not math.isfinite(v) else float(v) for v in full.center_of_mass
        ]
        metrics["com_true_m"] = [float(v) for v in np.asarray(result.center_of_mass)[0]]
        metrics["com_mass_kg"] = float(full.mass)
    if spec.kind == "drop":
        est = series["mass_estimate"]
        before = (t >= DROP_RELEASE - 1.0) & (t < DROP_RELEASE)
        tail = t >= t[-1] - 1.0
        new_mass = float(carried[-1])
        settled = float(np.mean(est[tail]))
        metrics["drop"] = {
            "mass_before_kg": float(np.mean(est[before])),
            "mass_after_kg": settled,
            "true_mass_before_kg": float(carried[0]),
            "true_mass_after_kg": new_mass,
            "release_time_s": DROP_RELEASE,
            "settle_time_s": settle_time(t, est, DROP_RELEASE, settled),
            "settle_time_true_mass_s": settle_time(t, est, DROP_RELEASE, new_mass),
            "pulley_aware_mass_after_kg": float(np.mean(aware_mass[t[idx] >= t[-1] - 1.0])),
            "pulley_aware_settle_time_true_mass_s": settle_time(
                t[idx], aware_mass, DROP_RELEASE, new_mass
            ),
        }
    return {"metrics": metrics, "series": series}


def run_one(spec: RunSpec) -> dict[str, Any]:
    """Simulate and analyse one run (the unit of work of the process pool)."""
    from cablerobot.parallel.simulation import Simulator
    from cablerobot.robotfile import load_parallel_robot

    start = time.perf_counter()
    robot = load_parallel_robot("caroca")
    if robot.control is None or robot.pulleys is None:
        raise StudyError("the caroca preset needs its control and pulleys sections")
    traj = _trajectory(spec.kind)
    controller = make_controller(spec.controller, robot, traj, true_mass=spec.total_mass)
    release = DROP_RELEASE if spec.kind == "drop" else None
    sim = Simulator(
        robot,
        payloads=_payloads(robot, spec.total_mass, release),
        pulleys=True,
        dt=1e-3,
        control_period=robot.control.period,
        seed=spec.seed,
    )
    result = sim.run(
        traj,
        controller,
        duration=spec.duration,
        controller_name=spec.controller,
        trajectory_name=spec.kind,
    )
    out = analyse_run(spec, result, robot)
    out["metrics"]["wall_time_s"] = time.perf_counter() - start
    return out


def run_study(
    runs: Sequence[RunSpec],
    *,
    workers: int = 2,
    progress: Callable[[RunSpec], None] | None = None,
) -> dict[str, dict[str, Any]]:
    """Run the given simulations in a pool of ``workers`` processes; results keyed by run key."""
    out: dict[str, dict[str, Any]] = {}
    if workers <= 1:
        for spec in runs:
            out[spec.key] = run_one(spec)
            if progress is not None:
                progress(spec)
        return out
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(run_one, spec): spec for spec in runs}
        for fut in as_completed(futures):
            spec = futures[fut]
            out[spec.key] = fut.result()
            if progress is not None:
                progress(spec)
    return out


# ----------------------------------------------------------------------------------- summary


def _reduction(pd: float, other: float) -> float:
    return (1.0 - other / pd) * 100.0


def summarise(results: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """``metrics.json``: every number of the report, with the issue's keys (runs, drop, rotation)
    and the targets of issue 4 §4, each with its value and whether it is met."""
    runs = [
        results[f"{c}-{m:.0f}"]["metrics"]
        for c in CONTROLLER_NAMES
        for m in MASSES
        if f"{c}-{m:.0f}" in results
    ]
    for r in runs:
        if r["controller"] != "PDFFRT":
            # only PDFFRT estimates the mass (the other controllers do not run the estimator)
            r["mass_estimate_mean_kg"] = None
            r["mass_estimate_std_kg"] = None
    by = {(r["controller"], r["total_mass_kg"]): r for r in runs}
    out: dict[str, Any] = {"runs": runs}
    rot = results.get("rotation", {}).get("metrics")
    if rot is not None:
        out["rotation"] = {
            "mass_estimate_std_kg": rot["mass_estimate_std_kg"],
            "mass_estimate_mean_kg": rot["mass_estimate_mean_kg"],
            "pulley_aware_mass_std_kg": rot["pulley_aware_mass_std_kg"],
            "pulley_aware_mass_mean_kg": rot["pulley_aware_mass_mean_kg"],
            "com_estimate_m": rot.get("com_estimate_m"),
            "com_true_m": rot.get("com_true_m"),
            "z_max_mm": rot["z_max_mm"],
            "orientation_max_mrad": rot["orientation_max_mrad"],
        }
    drop = results.get("drop", {}).get("metrics")
    if drop is not None:
        out["drop"] = drop["drop"]
    beyond = results.get(BEYOND_KEY, {}).get("metrics")
    if beyond is not None:
        out["pulley_aware_controller"] = {
            k: beyond[k]
            for k in (
                "controller",
                "total_mass_kg",
                "z_rms_mm",
                "z_max_mm",
                "z_std_mm",
                "xy_max_mm",
                "study_z_rms_mm",
                "study_z_max_mm",
                "mass_estimate_mean_kg",
                "mass_estimate_std_kg",
                "mass_estimate_error_pct",
            )
        }
    table1 = []
    for m in MASSES:
        r = by.get(("PDFFRT", m))
        if r is None:
            continue
        paper = PAPER["table1"][m]
        table1.append(
            {
                "total_mass_kg": m,
                "paper_mean_kg": paper["mean_kg"],
                "paper_error_pct": paper["error_pct"],
                "paper_std_kg": paper["std_kg"],
                "mean_kg": r["mass_estimate_mean_kg"],
                "error_pct": r["mass_estimate_error_pct"],
                "std_kg": r["mass_estimate_std_kg"],
                "pulley_aware_mean_kg": r["pulley_aware_mass_mean_kg"],
                "pulley_aware_error_pct": r["pulley_aware_error_pct"],
                "pulley_aware_std_kg": r["pulley_aware_mass_std_kg"],
                "geometric_ratio_mean": r["geometric_ratio_mean"],
            }
        )
    out["table1"] = table1
    out["targets"] = _targets(by, out)
    return out


def _target(name: str, value: Any, goal: str, met: bool | None, paper: str) -> dict[str, Any]:
    return {"target": name, "value": value, "goal": goal, "met": met, "paper": paper}


def _targets(by: dict[tuple[str, float], dict[str, Any]], out: dict[str, Any]) -> list[Any]:
    t: list[dict[str, Any]] = []
    rt = [by[("PDFFRT", m)] for m in MASSES if ("PDFFRT", m) in by]
    plus = [by[("PDFF+", m)] for m in MASSES if ("PDFF+", m) in by]
    if rt:
        worst = max(r["z_max_mm"] for r in rt)
        t.append(
            _target(
                "PDFFRT max |z error|, all masses (true pose)",
                worst,
                "< 5 mm",
                worst < 5.0,
                "< 5 mm",
            )
        )
        worst_s = max(r["study_z_max_mm"] for r in rt)
        t.append(
            _target(
                "PDFFRT max |z error|, all masses (study's measure: FGM from encoders)",
                worst_s,
                "< 5 mm",
                worst_s < 5.0,
                "< 5 mm",
            )
        )
    if rt and len(plus) == len(rt):
        gap = max(abs(a["z_rms_mm"] - b["z_rms_mm"]) for a, b in zip(rt, plus, strict=True))
        t.append(
            _target(
                "|RMS z(PDFFRT) − RMS z(PDFF+)|, worst mass",
                gap,
                "≤ 1 mm",
                gap <= 1.0,
                "close (Fig. 15)",
            )
        )
        gap_s = max(
            abs(a["study_z_rms_mm"] - b["study_z_rms_mm"]) for a, b in zip(rt, plus, strict=True)
        )
        t.append(
            _target(
                "|RMS z(PDFFRT) − RMS z(PDFF+)|, worst mass (study's measure)",
                gap_s,
                "—",
                None,
                "close (Fig. 15)",
            )
        )
    if ("PD", 615.0) in by:
        pd = by[("PD", 615.0)]["z_rms_mm"]
        t.append(_target("PD RMS z error at 615 kg", pd, "≈ 60 mm (plausible)", None, "60 mm"))
        if ("PDFFRT", 615.0) in by:
            red = _reduction(pd, by[("PDFFRT", 615.0)]["z_rms_mm"])
            t.append(
                _target(
                    "RMS z reduction vs PD at 615 kg, PDFFRT", red, "≥ 85 %", red >= 85.0, "91 %"
                )
            )
        if ("PDFF", 615.0) in by:
            red = _reduction(pd, by[("PDFF", 615.0)]["z_rms_mm"])
            t.append(
                _target(
                    "RMS z reduction vs PD at 615 kg, PDFF",
                    red,
                    "45–70 %",
                    45.0 <= red <= 70.0,
                    "58 %",
                )
            )
        pd_s = by[("PD", 615.0)]["study_z_rms_mm"]
        for c in ("PDFFRT", "PDFF"):
            if (c, 615.0) in by:
                red = _reduction(pd_s, by[(c, 615.0)]["study_z_rms_mm"])
                t.append(
                    _target(
                        f"RMS z reduction vs PD at 615 kg, {c} (study's measure)",
                        red,
                        "—",
                        None,
                        "91 %" if c == "PDFFRT" else "58 %",
                    )
                )
    if by:
        xy = max(r["xy_max_mm"] for r in by.values())
        t.append(
            _target(
                "max |x|, |y| error, every controller and mass (true pose)",
                xy,
                "< 10 mm",
                xy < 10.0,
                "< 10 mm",
            )
        )
        xy_s = max(r["study_xy_max_mm"] for r in by.values())
        t.append(
            _target(
                "max |x|, |y| error, every controller and mass (study's measure)",
                xy_s,
                "< 10 mm",
                xy_s < 10.0,
                "< 10 mm",
            )
        )
    for row in out.get("table1", []):
        m = row["total_mass_kg"]
        t.append(
            _target(
                f"fixed-exit estimator error at {m:.0f} kg (Table 1)",
                row["error_pct"],
                "under-estimates by a few % (1–10 %)",
                -10.0 <= row["error_pct"] <= -1.0,
                f"−{PAPER['table1'][m]['error_pct']:.0f} %",
            )
        )
        t.append(
            _target(
                f"pulley-aware estimator error at {m:.0f} kg",
                row["pulley_aware_error_pct"],
                "within 1 %",
                abs(row["pulley_aware_error_pct"]) <= 1.0,
                "— (study's future work)",
            )
        )
    if "pulley_aware_controller" in out:
        pa = out["pulley_aware_controller"]
        t.append(
            _target(
                "beyond the study: PDFFRT on the pulley-aware model, 615 kg, max |z| (true pose)",
                pa["z_max_mm"],
                "< 5 mm",
                pa["z_max_mm"] < 5.0,
                "—",
            )
        )
        t.append(
            _target(
                "beyond the study: PDFFRT on the pulley-aware model, 615 kg, max |x|, |y| (true pose)",
                pa["xy_max_mm"],
                "< 10 mm",
                pa["xy_max_mm"] < 10.0,
                "—",
            )
        )
    if "rotation" in out:
        std = out["rotation"]["mass_estimate_std_kg"]
        t.append(
            _target(
                "mass estimate STD during the rotations",
                std,
                "stable (paper 1.1 kg)",
                None,
                "1.1 kg",
            )
        )
    if "drop" in out:
        d = out["drop"]
        st = d["settle_time_s"]
        t.append(
            _target(
                "M2 drop: settle within 2 % of the settled estimate",
                st,
                "< 2 s",
                st is not None and st < 2.0,
                "< 2 s",
            )
        )
        st2 = d["settle_time_true_mass_s"]
        t.append(
            _target(
                "M2 drop: settle within 2 % of the true new mass (fixed exits)",
                st2,
                "< 2 s",
                st2 is not None and st2 < 2.0,
                "—",
            )
        )
        st3 = d["pulley_aware_settle_time_true_mass_s"]
        t.append(
            _target(
                "M2 drop: settle within 2 % of the true new mass (pulley-aware)",
                st3,
                "< 2 s",
                st3 is not None and st3 < 2.0,
                "—",
            )
        )
    return t


# ----------------------------------------------------------------------------------- bias


def geometric_bias(
    robot: Any, poses: FloatArray, mass: float, center_of_mass: FloatArray, reference: str
) -> FloatArray:
    """Relative error of the fixed-exit estimator from geometry alone, ``Σ t û_z / Σ t u_z − 1``.

    The tensions are the least-norm static ones of the *pulley* plant (``W'⁺ (−w_g)``) at each pose,
    ``u`` the true cable directions, ``û`` the fixed-exit model's; the pulleys' exit-point reference
    is ``"home_pose"`` (the model's A_i is where the cable leaves the pulley at the home pose),
    ``"swivel_axis"`` (A_i on the swivel axis) or ``"pulley_centre"`` (A_i the wheel's centre).

    Parameters
    ----------
    robot : ParallelRobot
        With a ``pulleys`` section.
    poses : ndarray, shape (n, 6)
    mass : float
        kg.
    center_of_mass : ndarray, shape (3,)
        In Fp (m).
    reference : str

    Returns
    -------
    ndarray, shape (n,)
    """
    from dataclasses import replace

    from cablerobot.parallel.simulation import Plant

    pulleys = replace(robot.pulleys, reference=reference)
    plant = Plant.from_robot(replace(robot, pulleys=pulleys), pulleys=True)
    geo = plant.cable_geometry(poses)
    wg = robot.gravity_wrench(poses, mass=mass, center_of_mass=center_of_mass)
    t = np.einsum("nij,nj->ni", np.linalg.pinv(geo.wrench_matrix), -wg)
    model = robot.inverse_geometry(poses).unit_vectors[..., 2]
    ratio: FloatArray = np.sum(t * model, axis=1) / np.sum(t * geo.unit_vectors[..., 2], axis=1)
    return ratio - 1.0


REFERENCE_WORDS = {
    "pulley_centre": "A_i at the centre of the pulley wheel",
    "home_pose": "A_i where the cable leaves the pulley with the platform at C",
    "swivel_axis": "A_i on the swivel axis, where the cable meets the pulley",
}


def _notes(summary: dict[str, Any], bias: dict[str, float], reference: str) -> list[str]:
    """Plain-language reasons for the numbers, each sentence built from the measured values."""
    by = {(r["controller"], r["total_mass_kg"]): r for r in summary["runs"]}
    targets = {t["target"]: t for t in summary["targets"]}
    notes: list[str] = []
    rt = [by[("PDFFRT", m)] for m in MASSES if ("PDFFRT", m) in by]
    plus = [by[("PDFF+", m)] for m in MASSES if ("PDFF+", m) in by]
    if rt:
        worst = max(r["z_max_mm"] for r in rt)
        worst_study = max(r["study_z_max_mm"] for r in rt)
        kin_z = max(r["kinematic_z_max_mm"] for r in rt)
        kin_xy = max(r["kinematic_xy_max_mm"] for r in rt)
        xy = max(r["xy_max_mm"] for r in by.values())
        xy_study = max(r["study_xy_max_mm"] for r in by.values())
        line = (
            f"Errors against the true pose versus the study's measure. PDFFRT's largest |z error| is "
            f"{worst:.1f} mm against the simulator's true pose and {worst_study:.1f} mm with the "
            "study's own measure (the fixed-exit forward geometric model solved from the encoder "
            "lengths, which is what the paper's '< 5 mm' is); the largest x, y error of any run is "
            f"{xy:.1f} mm against the true pose and {xy_study:.1f} mm with the study's measure. "
        )
        if plus:
            line += (
                f"PDFF+, which knows the mass, reaches {max(r['z_max_mm'] for r in plus):.1f} mm in "
                "z against the true pose: the difference is not the estimator's. "
            )
        line += (
            f"It is the pulleys' kinematic error, up to {kin_z:.1f} mm in z and {kin_xy:.1f} mm in "
            "x, y: the pulley-aware forward geometric model and the fixed-exit one, solved from the "
            "same encoder readings, differ by that much. The encoders are homed at the start pose A "
            "(q = 0), where model and plant agree; away from A the real path length over the pulley "
            "changes differently from the fixed-exit model's length. A controller fed by the "
            "encoders and the fixed-exit model cannot see this error, and the study's error measure "
            "cannot either: the paper's accuracy figures are relative to the model, as ours with the "
            "study's measure are. We did not change the plant to remove it."
        )
        notes.append(line)
    pd = by.get(("PD", 615.0))
    red = targets.get("RMS z reduction vs PD at 615 kg, PDFFRT")
    red_s = targets.get("RMS z reduction vs PD at 615 kg, PDFFRT (study's measure)")
    if pd is not None and red is not None and red_s is not None and ("PDFFRT", 615.0) in by:
        floor = by[("PDFFRT", 615.0)]["z_rms_mm"]
        notes.append(
            f"At 615 kg PDFFRT reduces PD's RMS z error by {red['value']:.1f} % against the true "
            f"pose and by {red_s['value']:.1f} % with the study's measure (paper: 91 %). Against the "
            f"true pose every feedforward controller keeps an RMS of about {floor:.0f} mm, the "
            "kinematic error above, which no controller on the fixed-exit model removes; the "
            "reduction achieved by the feedforward is what the study's measure shows."
        )
    gap = targets.get("|RMS z(PDFFRT) − RMS z(PDFF+)|, worst mass")
    if gap is not None and ("PDFFRT", 615.0) in by and ("PDFF+", 615.0) in by:
        a, b = by[("PDFFRT", 615.0)], by[("PDFF+", 615.0)]
        notes.append(
            f"PDFFRT against PDFF+ (Fig. 15): their RMS z errors differ by at most {gap['value']:.2f} mm "
            f"against the true pose. With the study's measure PDFFRT is {a['study_z_rms_mm']:.1f} mm "
            f"RMS at 615 kg and PDFF+ {b['study_z_rms_mm']:.1f} mm: the fixed-exit estimate is low by "
            "about the factor by which the fixed-exit W⁺ under-states the real vertical force per "
            "newton of tension (geometric ratio "
            f"{a['geometric_ratio_mean']:.3f}), so the estimated mass in the fixed-exit feedforward "
            "produces about the right real force, while the true mass over-compensates and the PD "
            "has to correct it."
        )
    pa = summary.get("pulley_aware_controller")
    if pa is not None:
        notes.append(
            "Beyond the study, the same PDFFRT on a pulley-aware model (desired motor angles from "
            "the wrapped path lengths, feedforward and estimator with W'; the robot file's pulley "
            f"section, same plant and seed as PDFFRT-615) keeps the true z error at "
            f"{pa['z_rms_mm']:.1f} mm RMS, {pa['z_max_mm']:.1f} mm max, and x, y within "
            f"{pa['xy_max_mm']:.1f} mm, and estimates {pa['mass_estimate_mean_kg']:.1f} kg "
            f"({pa['mass_estimate_error_pct']:+.2f} %): the misses against the true pose above are the "
            "fixed-exit model's, which the study names as future work."
        )
    rows = summary.get("table1", [])
    if rows:
        errs = ", ".join(f"{r['error_pct']:+.2f} % at {r['total_mass_kg']:.0f} kg" for r in rows)
        aware = ", ".join(f"{r['pulley_aware_error_pct']:+.2f} %" for r in rows)
        few = all(-10.0 <= r["error_pct"] <= -1.0 for r in rows)
        others = "; ".join(
            f"{bias[ref] * 100:+.2f} % with {REFERENCE_WORDS[ref]}"
            for ref in REFERENCE_WORDS
            if ref != reference and ref in bias
        )
        notes.append(
            ("Table 1 is reproduced: " if few else "Table 1's bias is not reproduced: ")
            + f"the study's estimator (fixed exit points, desired pose) errs by {errs} (paper: −5, "
            f"−4, −5 %); the pulley-aware one by {aware}. Geometry alone explains the fixed-exit "
            "bias: with the true tensions and pose, the vertical tension resultant seen through the "
            "model's cable directions is, on average along the path, "
            f"{bias[reference] * 100:+.2f} % of the true one with the preset's exit points "
            f"({REFERENCE_WORDS[reference]}); for comparison {others}. The real cable leaves its "
            "pulley on the platform's side of the model's exit point and higher, so it is steeper "
            "than modelled and the model sees less vertical force. What remains beyond geometry (a "
            "few tenths of a percent) is the dynamometers' calibration error, drawn per run (gain "
            "STD 0.5 %, offset STD 5 N per sensor): the pulley-aware estimator, free of the "
            "geometric bias, errs by as much."
        )
    if pd is not None:
        notes.append(
            f"PD's RMS z error at 615 kg is {pd['z_rms_mm']:.1f} mm against the true pose and "
            f"{pd['study_z_rms_mm']:.1f} mm with the study's measure (paper: 60 mm). The PD gains "
            "were chosen once on the empty platform by a stated criterion (largest static sag of the "
            "MP alone ≤ 40 mm along the path; robot file, control section), not fitted to the "
            "paper's 60 mm."
        )
    rot = summary.get("rotation")
    if rot is not None:
        notes.append(
            f"During the rotations the estimate's STD is {rot['mass_estimate_std_kg']:.2f} kg (paper: "
            "1.1 kg): the simulated platform has no structural vibration besides the cables' axial "
            "elasticity, and the dynamometer noise (10 N per cable) averages out in the filter."
        )
    drop = summary.get("drop")
    if drop is not None:
        notes.append(
            "M2 drop: settle_time_s is measured from the release until the estimate stays within "
            f"2 % of its settled value ({drop['mass_after_kg']:.1f} kg, the mean of the last second): "
            f"{_fmt_s(drop['settle_time_s'])}. Against the true new mass "
            f"({drop['true_mass_after_kg']:.0f} kg) the fixed-exit estimate is "
            f"{_fmt_s(drop['settle_time_true_mass_s'])}, being biased as in Table 1; the pulley-aware "
            f"one settles within 2 % of the true new mass in "
            f"{_fmt_s(drop['pulley_aware_settle_time_true_mass_s'])}."
        )
    missed = [t["target"] for t in summary["targets"] if t["met"] is False]
    if missed:
        notes.append("Targets not met: " + "; ".join(missed) + ". Each is explained above.")
    return notes


def _fmt_s(v: float | None) -> str:
    return "never within 2 % in the record" if v is None else f"{v:.2f} s"


def reproduce(
    out: str | Path,
    *,
    duration: float | None = None,
    workers: int | None = None,
    progress: Callable[[RunSpec], None] | None = None,
) -> dict[str, Any]:
    """Run the whole study and write ``report.html`` and ``metrics.json`` into ``out``.

    Parameters
    ----------
    out : path
        Output folder (written whole or not at all).
    duration : float, optional
        Shorten every run (s), for tests; default the study's full scenarios.
    workers : int, optional
        Processes (default ``min(2, os.cpu_count())``).
    progress : callable, optional
        Called with each finished :class:`RunSpec`.

    Returns
    -------
    dict
        The content of ``metrics.json``.
    """
    from cablerobot.parallel.simulation.payloads import STUDY_PLATE_THICKNESS, STUDY_PLATE_WIDTH
    from cablerobot.parallel.study_report import figures, render
    from cablerobot.robotfile import load_parallel_robot

    start = time.perf_counter()
    n_workers = workers if workers is not None else min(2, os.cpu_count() or 1)
    runs = sorted(study_runs(duration), key=lambda s: s.kind != "trajectory")
    results = run_study(runs, workers=n_workers, progress=progress)
    summary = summarise(results)
    robot = load_parallel_robot("caroca")
    path = _trajectory("trajectory").sample(np.arange(0.0, 30.0, 0.5)).pose
    (m2,) = _payloads(robot, 615.0, None)
    com = m2.mass * np.asarray(m2.center_of_mass) / 615.0
    assert robot.pulleys is not None
    reference = str(robot.pulleys.reference)
    bias_series = {ref: geometric_bias(robot, path, 615.0, com, ref) for ref in REFERENCE_WORDS}
    bias = {ref: float(np.mean(v)) for ref, v in bias_series.items()}
    summary["geometric_bias_615_kg"] = {
        "preset_reference": reference,
        **{f"reference_{ref}_mean_pct": v * 100.0 for ref, v in bias.items()},
        **{f"reference_{ref}_min_pct": float(np.min(v) * 100.0) for ref, v in bias_series.items()},
        **{f"reference_{ref}_max_pct": float(np.max(v) * 100.0) for ref, v in bias_series.items()},
    }
    notes = _notes(summary, bias, reference)
    summary["notes"] = notes
    figs = figures(
        results, bias_time=np.arange(0.0, 30.0, 0.5), bias_series=bias_series, reference=reference
    )
    gains = robot.control
    assert gains is not None
    setup = {
        "robot": "caroca preset (exit points: CASPR CAROCA_cables.xml; platform 366 kg)",
        "plant": "swivel pulleys 150 mm on, elastic cables, drives with friction, quantised encoders, "
        "noisy dynamometers with calibration errors; 1 ms physics step",
        "controllers' model": "fixed exit points (no pulleys), platform mass 366 kg",
        "control period": f"{gains.period} s",
        "gains": f"kp {gains.kp} N·m/rad, kd {gains.kd} N·m·s/rad (motor side), tuned once on the "
        "empty platform (see the robot file)",
        "friction compensation": f"F_c {gains.coulomb_friction} N·m, F_v {gains.viscous_friction} "
        f"N·m·s/rad, sign ramp over ±{gains.friction_speed_band} rad/s",
        "estimator filter": f"first-order low-pass, τ = {gains.estimator_time_constant} s",
        "payloads": f"steel plates {STUDY_PLATE_WIDTH} m wide, {STUDY_PLATE_THICKNESS * 1e3:.0f} mm "
        "thick under the platform (M1 122 kg, M2 249 kg; cablerobot.parallel.simulation.study_plate)",
        "drop": f"MP + M2 held at C, M2 released at {DROP_RELEASE} s",
        "runs": ", ".join(f"{s.key} (seed {s.seed})" for s in runs),
        "duration": "full scenarios" if duration is None else f"shortened to {duration} s",
    }
    elapsed = time.perf_counter() - start
    summary["wall_time_s"] = elapsed
    setup["wall time"] = f"{elapsed:.1f} s with {n_workers} process(es)"
    page = render(summary, figs, notes, setup)
    with staged_directory(out) as stage:
        atomic_write_text(stage / "report.html", page)
        atomic_write_json(stage / "metrics.json", summary)
    return summary
