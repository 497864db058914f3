"""Geometric models of the CAROCA preset (8 cables): batched inverse model and forward model."""

from __future__ import annotations

import statistics

import numpy as np
from scipy.optimize import least_squares

from _bench import Row, best_time, per_call_times
from cablerobot import load_parallel_robot
from cablerobot.spatial import rpy_to_matrix
from cablerobot.trajectory import load_trajectory


def run() -> list[Row]:
    robot = load_parallel_robot("caroca")
    rng = np.random.default_rng(1)
    rows: list[Row] = []

    # 1. Batched inverse geometric model + wrench matrix, 1e6 poses in batches of 10 000 and in
    #    one batch of 1e6 (448 MB of results, whose first touch costs a lot on virtual machines).
    n = 1_000_000
    poses = robot.home_pose + np.hstack(
        [rng.uniform(-0.5, 0.5, (n, 3)), rng.uniform(-0.2, 0.2, (n, 3))]
    )
    batch = 10_000
    chunks = [poses[k : k + batch] for k in range(0, n, batch)]
    batched = best_time(lambda: [robot.inverse_geometry(c) for c in chunks], repeat=5)
    whole = best_time(lambda: robot.inverse_geometry(poses), repeat=3)
    loop_n = 5000
    loop = best_time(
        lambda: [robot.inverse_geometry(x).wrench_matrix for x in poses[:loop_n]], repeat=3
    )
    whole_rate, loop_rate = n / whole, loop_n / loop
    rows.append(
        Row(
            "inverse model + W, one batch of 1e6 poses (448 MB of results)",
            whole_rate,
            "poses/s",
            baseline="loop calling the single-pose function",
            baseline_value=loop_rate,
            ratio=whole_rate / loop_rate,
            target=">= 2e6 poses/s and >= 50x the loop",
            passed=whole_rate >= 2e6 and whole_rate / loop_rate >= 50,
        )
    )
    rows.append(
        Row(
            "inverse model + W, 1e6 poses in batches of 1e4",
            n / batched,
            "poses/s",
            baseline="loop calling the single-pose function",
            baseline_value=loop_rate,
            ratio=(n / batched) / loop_rate,
        )
    )

    # 2. Forward model warm-started along the test trajectory (10 ms samples).
    traj = load_trajectory("caroca-test")
    samples = traj.sample(np.arange(0.0, traj.duration, 0.01)).pose
    lengths = robot.cable_lengths(samples)
    solver = robot.forward_solver()
    solver.solve(lengths[0], samples[0])
    ours = per_call_times(lambda k: solver.solve(lengths[k]), len(lengths))

    a, b = robot.exit_points, robot.anchor_points
    state = {"x": samples[0].copy()}

    def residual(x: np.ndarray, target: np.ndarray) -> np.ndarray:
        vec = a - x[:3] - b @ rpy_to_matrix(x[3:]).T
        out: np.ndarray = np.sqrt(np.einsum("ij,ij->i", vec, vec)) - target
        return out

    def scipy_solve(k: int) -> None:
        res = least_squares(
            lambda x: residual(x, lengths[k]),
            state["x"],
            jac="2-point",
            method="lm",
            xtol=1e-12,
            ftol=1e-12,
        )
        state["x"] = res.x

    count = 1500
    theirs = per_call_times(scipy_solve, count)
    med, med_scipy = statistics.median(ours), statistics.median(theirs)
    rows.append(
        Row(
            "forward model, warm start along caroca-test, median per solve",
            med * 1e6,
            "us",
            baseline="scipy.optimize.least_squares (LM, 2-point numeric Jacobian), same warm start",
            baseline_value=med_scipy * 1e6,
            ratio=med_scipy / med,
            target="<= 100 us and >= 10x scipy",
            passed=med <= 100e-6 and med_scipy / med >= 10,
        )
    )
    return rows
