"""The loops of :func:`~uvms_pin.sim.simulate.simulate`, one per way of integrating.

=========================================  ==============================================
loop                                       runs
=========================================  ==============================================
:func:`compiled_fixed_step_loop`           RKMK4 in the core, samples recorded into arrays
                                           (a drive the core covers: constant force,
                                           quintic or sampled motion)
:func:`python_fixed_step_loop`             RKMK4 in Python, a sample by single calls
                                           (a thrust law, another motion type)
:func:`adaptive_loop`                      scipy's DOP853 on the manifold (``"adaptive"``)
:func:`controlled_loop`                    a controller at the control rate, through
                                           :class:`~uvms_pin.sim.simulator.Simulator`
=========================================  ==============================================

Each takes ``(uvms, drive, options, q, v)`` (the compiled loop also its plan): the
system, what drives it (:class:`uvms_pin.sim.drive.Drive`), the checked options
(:class:`uvms_pin.sim.simulate_options.SimulateOptions`) and the checked initial
state, and runs inside the one error wrapper
(:func:`uvms_pin.sim.failures.run_failures`).
"""

from uvms_pin.sim.loops.adaptive import adaptive_loop
from uvms_pin.sim.loops.compiled import compiled_fixed_step_loop
from uvms_pin.sim.loops.controlled import controlled_loop
from uvms_pin.sim.loops.fixed_step import python_fixed_step_loop

__all__ = [
    "adaptive_loop",
    "compiled_fixed_step_loop",
    "controlled_loop",
    "python_fixed_step_loop",
]
