"""Schema of parallel-robot files (``kind: parallel``, the default).

A file has these top-level keys (SI units throughout)::

    name: caroca                      # required
    description: "..."                # optional free text
    home_pose: [0, 0, 1.3, 0, 0, 0]   # optional, m and rad: start of the forward geometric model
    cables:                           # required, at least 6
      - name: "1"                     # optional, default its 1-based index
        exit_point: [1.659, -2.850, 3.221]   # A_i, base frame Fb, m
        anchor_point: [0.75, 0.50, 0.50]     # B_i, platform frame Fp, m
        tension_min: 0.0              # N, optional (default 0)
        tension_max: 10000.0          # N, optional (default: no upper bound)
    platform:                         # required
      mass: 366.0                     # kg
      center_of_mass: [0, 0, 0]       # Fp, m
      inertia: [[99.1, 0, 0], [0, 99.1, 0], [0, 0, 137.3]]  # about the CoM, Fp, kg m^2

:func:`build` validates a parsed mapping and returns a :class:`~cablerobot.parallel.robot.ParallelRobot`;
every problem is reported with its key path (:class:`~cablerobot.errors.RobotFileError`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Any, Literal

import numpy as np
from annotated_types import Len
from pydantic import Field

from cablerobot.errors import Problem, RobotFileError
from cablerobot.parallel.control.parameters import ControlParameters
from cablerobot.parallel.robot import Cable, ParallelRobot, Platform, _frozen
from cablerobot.robotfile import validate_model
from cablerobot.schema_types import (
    Finite,
    Mat3,
    NonNegativeFinite,
    PositiveFinite,
    StrictModel,
    Vec3,
)

#: Degrees of freedom of the platform (spatial robots).
PLATFORM_DOF = 6


class CableSpec(StrictModel):
    """One entry of ``cables``."""

    name: str | None = None
    exit_point: Vec3
    anchor_point: Vec3
    tension_min: NonNegativeFinite = 0.0
    tension_max: PositiveFinite | None = None


class PlatformSpec(StrictModel):
    """The ``platform`` section."""

    mass: PositiveFinite
    center_of_mass: Vec3
    inertia: Mat3


class ControlSpec(StrictModel):
    """The optional ``control`` section: the controllers' gains and models, e.g.::

        control:
          period: 0.01                  # s, control period
          kp: 0.05                      # N m/rad, motor side
          kd: 0.01                      # N m s/rad
          winch_radius: 0.06            # m, the controller's model
          reduction: 40.0
          coulomb_friction: 0.2         # N m, eq. 14
          viscous_friction: 0.001       # N m s/rad
          friction_speed_band: 1.0      # rad/s
          estimator_time_constant: 0.25 # s

    See :class:`~cablerobot.parallel.control.parameters.ControlParameters` for each field.
    """

    period: PositiveFinite
    kp: PositiveFinite
    kd: NonNegativeFinite
    winch_radius: PositiveFinite
    reduction: PositiveFinite
    coulomb_friction: NonNegativeFinite
    viscous_friction: NonNegativeFinite
    friction_speed_band: PositiveFinite
    estimator_time_constant: PositiveFinite


class ParallelRobotSpec(StrictModel):
    """A whole parallel-robot file."""

    kind: Literal["parallel"] = "parallel"
    name: Annotated[str, Field(min_length=1)]
    description: str = ""
    home_pose: Annotated[list[Finite], Len(6, 6)] | None = None
    cables: list[CableSpec]
    platform: PlatformSpec
    # --- simulation sections (drives, cable model, pulleys, sensors) go here ---

    # --- control section goes here ---
    control: ControlSpec | None = None


def _semantic_problems(spec: ParallelRobotSpec) -> list[Problem]:
    """Checks that span several values: what a per-field type cannot say."""
    problems: list[Problem] = []
    inertia = np.array(spec.platform.inertia)
    if not np.allclose(inertia, inertia.T, rtol=1e-9, atol=1e-12):
        problems.append(
            Problem("platform.inertia", f"not symmetric (got {inertia.tolist()}); expected I = Iᵀ")
        )
    else:
        eig = np.linalg.eigvalsh(inertia)
        if eig[0] <= 0.0:
            problems.append(
                Problem(
                    "platform.inertia",
                    f"not positive definite (eigenvalues {np.round(eig, 6).tolist()} kg·m²); "
                    "expected all eigenvalues > 0",
                )
            )
    if len(spec.cables) < PLATFORM_DOF:
        problems.append(
            Problem(
                "cables",
                f"got {len(spec.cables)} cables; expected at least {PLATFORM_DOF} for a "
                f"{PLATFORM_DOF}-DoF platform",
            )
        )
    seen: dict[tuple[float, ...], int] = {}
    names: dict[str, int] = {}
    for i, c in enumerate(spec.cables):
        if c.tension_max is not None and c.tension_min > c.tension_max:
            problems.append(
                Problem(
                    f"cables[{i}].tension_min",
                    f"{c.tension_min} N exceeds tension_max {c.tension_max} N; "
                    "expected tension_min <= tension_max",
                )
            )
        key = (*c.exit_point, *c.anchor_point)
        if key in seen:
            problems.append(
                Problem(
                    f"cables[{i}]",
                    f"same exit_point {c.exit_point} and anchor_point {c.anchor_point} as "
                    f"cables[{seen[key]}]; expected distinct cables",
                )
            )
        seen.setdefault(key, i)
        name = c.name if c.name is not None else str(i + 1)
        if name in names:
            problems.append(
                Problem(f"cables[{i}].name", f"{name!r} is also the name of cables[{names[name]}]")
            )
        names.setdefault(name, i)
    return problems


def build(data: Mapping[str, Any], origin: str) -> ParallelRobot:
    """Validate a parsed parallel-robot mapping and build the robot.

    Parameters
    ----------
    data : mapping
        The parsed YAML document.
    origin : str
        File path or ``preset:NAME``, used in error messages.

    Raises
    ------
    RobotFileError
        Listing every problem, each with its key path.
    """
    spec = validate_model(ParallelRobotSpec, data, origin)
    problems = _semantic_problems(spec)
    if problems:
        raise RobotFileError(origin, problems)
    cables = tuple(
        Cable(
            name=c.name if c.name is not None else str(i + 1),
            exit_point=_frozen(c.exit_point),
            anchor_point=_frozen(c.anchor_point),
            tension_min=c.tension_min,
            tension_max=float("inf") if c.tension_max is None else c.tension_max,
        )
        for i, c in enumerate(spec.cables)
    )
    platform = Platform(
        mass=spec.platform.mass,
        center_of_mass=_frozen(spec.platform.center_of_mass),
        inertia=_frozen(spec.platform.inertia),
    )
    if spec.home_pose is not None:
        home = _frozen(spec.home_pose)
    else:
        exits = np.array([c.exit_point for c in spec.cables])
        anchors = np.array([c.anchor_point for c in spec.cables])
        home = _frozen([*(exits.mean(axis=0) - anchors.mean(axis=0)), 0.0, 0.0, 0.0])
    return ParallelRobot(
        name=spec.name,
        cables=cables,
        platform=platform,
        home_pose=home,
        description=spec.description.strip(),
        source=origin,
        # --- simulation fields ---
        # --- control fields ---
        control=None if spec.control is None else ControlParameters(**spec.control.model_dump()),
    )
