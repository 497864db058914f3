"""Cable-driven parallel robots (CDPRs): robot description, geometric and kinematic models.

Pure vectorised functions live in :mod:`~cablerobot.parallel.geometry` and
:mod:`~cablerobot.parallel.forward`; :class:`~cablerobot.parallel.robot.ParallelRobot` is the thin
typed object built from a robot file that calls them.
"""

from cablerobot.parallel.forward import ForwardGeometryResult, ForwardGeometrySolver
from cablerobot.parallel.geometry import (
    CableGeometry,
    cable_velocities,
    gravity_wrench,
    inverse_geometry,
    jacobian,
    wrench_matrix,
)
from cablerobot.parallel.robot import Cable, ParallelRobot, Platform

__all__ = [
    "Cable",
    "CableGeometry",
    "ForwardGeometryResult",
    "ForwardGeometrySolver",
    "ParallelRobot",
    "Platform",
    "cable_velocities",
    "gravity_wrench",
    "inverse_geometry",
    "jacobian",
    "wrench_matrix",
]
