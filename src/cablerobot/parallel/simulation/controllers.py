"""Controllers by name, for ``cablerobot simulate --controller NAME``.

Built in: ``motor-pd``, the default :class:`~cablerobot.parallel.simulation.pd.MotorPD`. Other
packages add theirs by listing a module in :data:`CONTROLLER_MODULES`; each such module defines
``CONTROLLERS``, a mapping from a name to a
:data:`~cablerobot.parallel.simulation.interface.ControllerFactory` (``factory(setup) ->
controller``, ``setup`` a :class:`~cablerobot.parallel.simulation.interface.ControllerSetup`).
"""

from __future__ import annotations

import importlib

from cablerobot.errors import CableRobotError
from cablerobot.parallel.simulation.interface import Controller, ControllerFactory, ControllerSetup
from cablerobot.parallel.simulation.pd import MotorPD

__all__ = ["CONTROLLER_MODULES", "available_controllers", "make_controller"]

#: Modules defining ``CONTROLLERS: Mapping[str, ControllerFactory]``.
CONTROLLER_MODULES: list[str] = ["cablerobot.parallel.control.registry"]


def _motor_pd(setup: ControllerSetup) -> Controller:
    return MotorPD.for_robot(setup.robot, setup.trajectory, setup.control_period)


def available_controllers() -> dict[str, ControllerFactory]:
    """Every controller name and its factory, the built-in ones first."""
    out: dict[str, ControllerFactory] = {"motor-pd": _motor_pd}
    for name in CONTROLLER_MODULES:
        out.update(importlib.import_module(name).CONTROLLERS)
    return out


def make_controller(name: str, setup: ControllerSetup) -> Controller:
    """Build the controller called ``name`` for a simulation.

    Raises
    ------
    CableRobotError
        If no controller has that name (the message lists the names).
    """
    factories = available_controllers()
    if name not in factories:
        raise CableRobotError(
            f"unknown controller {name!r}; available: {', '.join(sorted(factories))}"
        )
    return factories[name](setup)
