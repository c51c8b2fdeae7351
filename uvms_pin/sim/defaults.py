"""The defaults that ``simulate``, the ``Simulator`` and ``uvms simulate`` share.

:func:`~uvms_pin.sim.simulate.simulate`, :class:`~uvms_pin.sim.simulator.Simulator`
and ``uvms simulate`` (its ``--dt``: ``uvms_pin.cli.SIMULATE_DT``) read these.

One set, so that the same run gives the same answer whichever way it is started:

* :data:`DT`: the RKMK4 step, 5 ms. The bundled models' fastest mode at rest has a
  rate of about 110 1/s, for which RK4 is stable up to about 25 ms
  (:mod:`uvms_pin.sim.divergence`): a margin of 5.
* :data:`JOINT_LIMITS`: ``"stop"``, an inelastic stop at each joint's limits: a
  joint that passes its limit is a silently wrong answer. Where stops cannot apply
  (a prescribed motion, the ``"adaptive"`` method) the limits are ignored, and
  asking for ``"stop"`` or ``"error"`` there explicitly is refused.
* :data:`ACTUATION`: ``"generalized"``: a controller returns the generalized force
  tau (nv,), whatever the model; ``"thrusters"`` (commands, then joint torques) is
  asked for by name.
"""

from __future__ import annotations

__all__ = ["ACTUATION", "DT", "JOINT_LIMITS"]

DT = 0.005
"""Integrator step [s]."""

JOINT_LIMITS = "stop"
"""What a joint does at its limits: ``"stop"``, ``"ignore"`` or ``"error"``."""

ACTUATION = "generalized"
"""What a controller's output is: ``"generalized"`` (tau) or ``"thrusters"``."""
