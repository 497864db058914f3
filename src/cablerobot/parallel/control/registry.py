"""The study's controllers for ``cablerobot simulate --controller NAME`` (names ``PD``, ``PDFF``,
``PDFFRT``, ``PDFF+``): factories ``factory(setup) -> controller`` on the simulator's
:class:`~cablerobot.parallel.simulation.interface.ControllerSetup`.

The gains are the robot file's ``control`` section; PDFF+ is told ``setup.true_mass`` (the ideal
reference of the study), the others never read it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cablerobot.parallel.control.controllers import MotorSpaceController, make_controller


def _factory(name: str) -> Callable[[Any], MotorSpaceController]:
    def build(setup: Any) -> MotorSpaceController:
        return make_controller(
            name,
            setup.robot,
            setup.trajectory,
            true_mass=setup.true_mass if name == "PDFF+" else None,
        )

    build.__doc__ = f"Build the study's {name} controller for a simulation."
    return build


#: Controller factories by the study's names.
CONTROLLERS: dict[str, Callable[[Any], MotorSpaceController]] = {
    name: _factory(name) for name in ("PD", "PDFF", "PDFFRT", "PDFF+")
}
