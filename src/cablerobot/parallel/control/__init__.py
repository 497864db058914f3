"""Controllers and real-time payload estimation for cable-driven parallel robots (Picard 2018).

- :mod:`~cablerobot.parallel.control.parameters`: the ``control`` section of a robot file (gains,
  the controller's model of the transmission and of friction, the estimator's filter).
- :mod:`~cablerobot.parallel.control.pulleys`: pulley-aware inverse and forward geometry (the cable
  leaves a swivel pulley tangentially), pure vectorised functions.
- :mod:`~cablerobot.parallel.control.estimation`: payload mass and centre-of-mass estimation from
  cable tensions (the study's eq. 16–17, and the pulley-aware, 3-D extension).
- :mod:`~cablerobot.parallel.control.controllers`: PD, PDFF, PDFFRT and PDFF+ motor-space
  controllers on the simulator's interface ``controller(t, measurements) -> torques``, and the one
  registry of controllers by name (``CONTROLLERS``, ``make_controller``).

Only the dependency-free modules are imported here, so that :mod:`cablerobot.parallel.robot` can
import :class:`ControlParameters` without an import cycle.
"""

from cablerobot.parallel.control.parameters import ControlParameters

__all__ = ["ControlParameters"]
