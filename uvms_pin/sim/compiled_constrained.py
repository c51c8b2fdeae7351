"""The compiled constrained step: :class:`ConstrainedStepper`'s step in the core.

:class:`CompiledConstrainedStepper` is a
:class:`~uvms_pin.sim.constrained.ConstrainedStepper` (the same binding, checks and
errors at construction) whose step runs in the compiled core
(``uvms_pin/native/src/constrained_step.hpp``, ``_core.ConstrainedStep``): the same
velocity-level Moreau-Euler step, on Pinocchio's own constraint models (built once, here),
Jacobian, Delassus operator and ADMM, with no Python in the step. The Python step stays
the specification (tests/contact/test_compiled_step.py checks the two agree to the
solver's tolerance): a step the compiled code refuses (an argument it cannot read, a bad
state, a solve that fails) is taken again by the Python step, which gives its result or
its one-line error.

Warm start (``warm_start=True``, the Simulator's): the ADMM starts from the last step's
impulse of the same rows and is held to 1/100 of the tolerance (1e-8 by default), else
the step is solved cold, from zero, to the tolerance (the Python step's solve). The
tighter bound is needed: Pinocchio's ADMM accepts its start when the residuals there are
already below the tolerance (0 iterations), and the last impulse, step after step at
rest, then keeps a row-velocity residual just under 1e-6 m/s of one sign: the skids of a
vehicle at rest creep up by their margin (1e-6 m) in a few hundred steps and lift off
one by one; held to 1e-8 they stay (tests/contact/test_compiled_step.py, a drop and
7 s at rest on four skids). Warm, the ADMM also stays on the last step's point of an indeterminate
support's set of solutions (four skids of one rigid body): the per-point forces keep
the distribution of the touch-down, their resultant is the cold step's.

:func:`constrained_stepper` picks the compiled step when every constraint is a Weld,
PointAnchor or PlaneContact (other bodies stay on the Python path).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from uvms_pin.contact.forces import ConstraintForces
from uvms_pin.contact.settings import ContactSettings
from uvms_pin.contact.specs import Constraint, PlaneContact, PointAnchor, Weld
from uvms_pin.native._compiled import core_module
from uvms_pin.sim.constrained import IMPACT_TOLERANCE, STEP_SETTINGS, ConstrainedStepper

__all__ = ["CompiledConstrainedStepper", "constrained_stepper"]

FloatArray = NDArray[np.float64]

_KINDS = {Weld: 0, PointAnchor: 1, PlaneContact: 2}  # constrained_step.hpp, ConstraintKind
_INFO = ("rows", "iterations", "residual", "impact", "singular", "admm")  # StepInfo


def _placement_row(M: object) -> list[float]:
    """A placement as the core reads it: rotation row-major (9), translation (3)."""
    return [*np.asarray(M.rotation).ravel().tolist(),  # type: ignore[attr-defined]
            *np.asarray(M.translation).tolist()]  # type: ignore[attr-defined]


def _packed(model: object, bound: Sequence[Constraint], settings: ContactSettings,
            impact_tolerance: float, warm_start: bool) -> dict[str, np.ndarray]:
    """The constructor's arrays of ``_core.ConstrainedStep`` for the bound constraints."""
    kinds, joints, frames, targets, planes, starts, points = [], [], [], [], [], [0], []
    identity = [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0, 0, 0, 0]
    for spec in bound:
        frame = model.frames[model.getFrameId(spec.frame)]  # type: ignore[attr-defined]
        kinds.append(_KINDS[type(spec)])
        joints.append(frame.parentJoint)
        frames.append(_placement_row(frame.placement))
        plane = [0.0] * 15
        if isinstance(spec, Weld):
            targets.append(_placement_row(spec.placement))
        elif isinstance(spec, PointAnchor):
            targets.append(identity[:9] + np.asarray(spec.anchor).tolist())
            points.append(spec.point)
        else:
            targets.append(identity)
            plane = [*spec.normal.tolist(), spec.offset, spec.mu, spec.margin,
                     *spec.rotation.ravel().tolist()]
            points.extend(spec.points)
        planes.append(plane)
        starts.append(len(points))
    return {
        "kinds": np.array(kinds, dtype=np.int64), "joints": np.array(joints, dtype=np.int64),
        "frames": np.array(frames, dtype=np.float64).reshape(-1),
        "targets": np.array(targets, dtype=np.float64).reshape(-1),
        "planes": np.array(planes, dtype=np.float64).reshape(-1),
        "point_start": np.array(starts, dtype=np.int64),
        "points": np.array(points, dtype=np.float64).reshape(-1),
        "settings": np.array([settings.kp, settings.tolerance, settings.max_iterations,
                              settings.rank_tolerance, impact_tolerance, float(warm_start)],
                             dtype=np.float64)}


class CompiledConstrainedStepper(ConstrainedStepper):
    """:class:`ConstrainedStepper` with its step compiled (module docstring).

    The arguments and errors are :class:`ConstrainedStepper`'s, and ``warm_start``: start
    the ADMM from the last step's impulse (module docstring, "Warm start"; default
    False: the Python step's cold solve).
    """

    def __init__(self, uvms: object, constraints: Sequence[Constraint], q0: FloatArray,
                 settings: ContactSettings = STEP_SETTINGS,
                 impact_tolerance: float = IMPACT_TOLERANCE, *, warm_start: bool = False):
        super().__init__(uvms, constraints, q0, settings, impact_tolerance)
        core = uvms.core.core  # type: ignore[attr-defined]
        self._native = core_module.ConstrainedStep(
            core, **_packed(uvms.model, self.bound, settings, self.impact_tolerance,  # type: ignore[attr-defined]
                            bool(warm_start)))
        native = self._native
        self._q1, self._v1 = np.zeros(uvms.nq), np.zeros(uvms.nv)  # type: ignore[attr-defined]
        self._impulse, self._forces = np.zeros(native.rows_max), np.zeros(native.force_size)
        self._active = np.zeros(native.n_points, dtype=np.int8)
        self._info = np.zeros(len(_INFO))
        self._sampler: CompiledConstrainedStepper | None = None  # for samples
        self._warm_start = bool(warm_start)
        shapes = [(6,) if isinstance(s, Weld) else (3,) if isinstance(s, PointAnchor)
                  else (len(s.points), 3) for s in self.bound]
        ends = np.cumsum([int(np.prod(shape)) for shape in shapes])
        self._parts = [(int(end) - int(np.prod(shape)), int(end), shape)
                       for end, shape in zip(ends, shapes, strict=True)]

    def sample(self, q: FloatArray, v: FloatArray, tau: FloatArray, dt: float
               ) -> tuple[FloatArray, ConstraintForces]:
        """``(a, forces)`` of the step from ``(q, v)``, this stepper left as it was.

        Warm-started, a step would replace the warm start (the run's next step would
        change with the sample): the sample is a step of a second compiled stepper of the
        same constraints (made on first use; warm-started from its own last sample, so
        solved to the warm step's tolerance).
        """
        with self._lock:
            if not self._warm_start:
                return super().sample(q, v, tau, dt)
            if self._sampler is None:
                self._sampler = CompiledConstrainedStepper(
                    self.uvms, self.bound, self.uvms.check_configuration(q),  # type: ignore[attr-defined]
                    self.settings, self.impact_tolerance, warm_start=True)
            return ConstrainedStepper.sample(self._sampler, q, v, tau, dt)

    def step(self, q: FloatArray, v: FloatArray, tau: FloatArray, dt: float
             ) -> tuple[FloatArray, FloatArray, FloatArray, ConstraintForces]:
        """One step of ``dt`` [s]: ``(q1, v1, a, forces)``, as :meth:`ConstrainedStepper.step`."""
        with self._lock:
            if not self._native_step(q, v, tau, dt, self._q1, self._v1):
                return super().step(q, v, tau, dt)
            q1, v1 = self._q1.copy(), self._v1.copy()
            return q1, v1, (v1 - v) / dt, self._constraint_forces(dt)

    def step_into(self, q: FloatArray, v: FloatArray, tau: FloatArray, dt: float,
                  q1: FloatArray, v1: FloatArray) -> bool:
        """The compiled step into ``q1``, ``v1`` (contiguous float64), no forces.

        False when the compiled step refused it (nothing written, no impact counted):
        then :meth:`step` takes it (the Python step's result or error).
        """
        with self._lock:
            return self._native_step(q, v, tau, dt, q1, v1)

    def _native_step(self, q: FloatArray, v: FloatArray, tau: FloatArray, dt: float,
                     q1: FloatArray, v1: FloatArray) -> bool:
        """The compiled step into q1, v1; False when refused (nothing written)."""
        info = self._info
        try:
            status = self._native.step(q, v, tau, dt, q1, v1, self._impulse, self._forces,
                                       self._active, info)
        except TypeError:  # an argument nanobind cannot pass (dt None): the Python step
            return False
        if status != 0:
            return False
        if info[3]:
            self.impacts += 1
        return True

    def _constraint_forces(self, dt: float) -> ConstraintForces:
        info, forces = self._info, self._forces.copy()
        values = tuple(forces[a:b].reshape(shape) for a, b, shape in self._parts)
        return ConstraintForces(values, self.bound, "admm" if info[5] else "exact",
                                int(info[1]), float(info[2]), self._impulse[:int(info[0])] / dt)


def constrained_stepper(uvms: object, constraints: Sequence[Constraint], q0: FloatArray,
                        settings: ContactSettings = STEP_SETTINGS,
                        impact_tolerance: float = IMPACT_TOLERANCE, *,
                        compiled: bool = True, warm_start: bool = True) -> ConstrainedStepper:
    """The stepper of ``constraints``: compiled for the robot's own kinds (module docstring).

    ``compiled=False`` gives the Python :class:`ConstrainedStepper` (the specification);
    ``warm_start`` is the compiled one's.
    """
    kinds = isinstance(constraints, Sequence) and all(
        type(spec) in _KINDS for spec in constraints)
    if compiled and kinds:
        return CompiledConstrainedStepper(uvms, constraints, q0, settings, impact_tolerance,
                                          warm_start=warm_start)
    return ConstrainedStepper(uvms, constraints, q0, settings, impact_tolerance)
