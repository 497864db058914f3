"""Shared fixtures: robots of several geometries and a seeded random generator."""

from __future__ import annotations

import numpy as np
import pytest

from cablerobot import ParallelRobot, load_robot
from cablerobot.parallel.robot import Cable, Platform


def make_robot(
    name: str, exits: np.ndarray, anchors: np.ndarray, home: list[float], mass: float = 50.0
) -> ParallelRobot:
    """A parallel robot built in code (no file), for tests over several geometries."""
    cables = tuple(
        Cable(str(i + 1), np.array(a, float), np.array(b, float), 0.0, 1e4)
        for i, (a, b) in enumerate(zip(exits, anchors, strict=True))
    )
    platform = Platform(mass, np.zeros(3), np.diag([1.0, 1.0, 1.5]))
    return ParallelRobot(name, cables, platform, np.array(home, float))


def _cube(half: float) -> np.ndarray:
    s = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]], float) * half
    return s


@pytest.fixture(scope="session")
def caroca() -> ParallelRobot:
    return load_robot("caroca")


def robot_geometries() -> dict[str, ParallelRobot]:
    """Robots of several kinds for property tests, 6 to 8 cables.

    - ``caroca``: the suspended 8-cable preset;
    - ``fully-constrained-8``: 8 cables from the corners of a 2 m cube to the corners of a 0.4 m
      cube (bottom four permuted), in wrench closure around its centre (checked by an LP in
      ``test_geometry_kinds_are_what_they_say``);
    - ``crossed-8``: 8 cables in a 2 m cube, IPAnema-like crossing, not in wrench closure at home;
    - ``suspended-6-shared``: 6 cables whose exit points coincide in pairs (Stewart-like);
    - ``cube-7``: 7 cables (the previous cube robot less one).
    """
    robots: dict[str, ParallelRobot] = {"caroca": load_robot("caroca")}
    cube = np.array([[x, y, z] for z in (1, -1) for x, y in [(1, 1), (1, -1), (-1, -1), (-1, 1)]])
    robots["fully-constrained-8"] = make_robot(
        "closure-8", cube.astype(float), 0.2 * cube[[0, 1, 2, 3, 5, 7, 4, 6]], [0, 0, 0, 0, 0, 0]
    )
    corners = _cube(1.0)
    exits = np.array([[*c, z] for z in (1.0, -1.0) for c in corners])
    anchors = np.array([[*c, z] for z in (-0.1, 0.1) for c in _cube(0.15)[[1, 2, 3, 0]]])
    robots["crossed-8"] = make_robot("crossed-8", exits, anchors, [0, 0, 0, 0, 0, 0])
    ang = np.radians([90.0, 210.0, 330.0])
    tops = np.stack([2.0 * np.cos(ang), 2.0 * np.sin(ang), np.full(3, 3.0)], axis=1)
    exits6 = np.repeat(tops, 2, axis=0)
    bang = np.radians([60.0, 120.0, 180.0, 240.0, 300.0, 360.0]) - np.radians(30.0)
    anchors6 = np.stack([0.3 * np.cos(bang), 0.3 * np.sin(bang), np.zeros(6)], axis=1)
    robots["suspended-6-shared"] = make_robot("s6", exits6, anchors6, [0, 0, 1.5, 0, 0, 0])
    exits7 = np.vstack([exits[:4], exits[4:7]])
    anchors7 = np.vstack([anchors[:4], anchors[4:7]])
    robots["cube-7"] = make_robot("cube-7", exits7, anchors7, [0, 0, 0, 0, 0, 0])
    return robots


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20181026)
