// The stepper arguments of the compiled core's simulation methods (rk4_run in
// bindings.cpp, rk4_record in bindings_record.hpp), read one way for both: the
// prescribed motion (times, points) and the joint limits (lower, upper, events, mode).
#pragma once

#include "buffer.hpp"
#include "stepper.hpp"

namespace uvms_bindings {

// The motion (times, points) as stepper.hpp reads it: quintic waypoints (a row per
// time), a piecewise cubic (4 rows per interval) or none; false for other sizes.
inline bool read_motion(const Buffer& times, const Buffer& points, int nd, uvms::JointMotion& m) {
  const Py_ssize_t nt = times.dim(0), rows = points.dim(0);
  if (!(rows == nt || (nt >= 2 && rows == 4 * (nt - 1)) || (nt == 0 && rows == 0)))
    return false;
  m.times = times.data();
  m.points = points.data();
  m.n_times = static_cast<int>(nt);
  m.n_rows = static_cast<int>(rows);
  m.nd = nd;
  return true;
}

// The joint limits of a run of n_steps steps (free dynamics only): nothing read for
// LIMIT_IGNORE; else lower, upper (nd,) and the int8 events (n_steps, nd). false for
// arrays the core cannot read, a mode it does not know, or limits with a motion.
inline bool read_limits(nb::handle lower, nb::handle upper, nb::handle events, long n_steps,
                        Py_ssize_t nd, int mode, const uvms::JointMotion& motion,
                        uvms::JointLimits& limits) {
  if (mode == uvms::JointLimits::kIgnore) return true;
  Buffer Bl(lower, {nd}, false), Bu(upper, {nd}, false),
      Be(events, {n_steps, nd}, true, false, true);
  if (!(Bl.ok() && Bu.ok() && Be.ok() && motion.empty() &&
        (mode == uvms::JointLimits::kStop || mode == uvms::JointLimits::kError)))
    return false;
  limits.lower = Bl.data();
  limits.upper = Bu.data();
  limits.events = Be.bytes();
  limits.mode = mode;
  return true;
}

}  // namespace uvms_bindings
