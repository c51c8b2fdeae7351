// The thrust allocation of uvms_pin.native._core (allocation.hpp), a module function in
// its own translation unit. The same conventions as bindings.cpp: arguments read
// through NumPy's C API (buffer.hpp: exactly numpy.ndarray, float64 / int64 /
// int8, C-contiguous, aligned, of the expected shape, else kBadArray for the Python
// layer to handle), outputs caller-owned, a status code returned, the GIL released
// while computing.
#include <cstdint>

#include <nanobind/nanobind.h>

#include "allocation.hpp"
#include "buffer.hpp"

namespace nb = nanobind;
using uvms_bindings::Buffer;

void bind_allocation(nb::module_& m) {
  m.def(
      "allocate",
      [](nb::handle T, nb::handle w, nb::handle lo, nb::handle hi, double regularization,
         int pivot_passes, nb::handle curve_start, nb::handle curve_thrust,
         nb::handle curve_command, nb::handle min_command, nb::handle max_command,
         nb::handle forces, nb::handle commands, nb::handle wrench,
         nb::handle at_limit) -> int {
        Buffer BT(T, {6, -1}, false);
        if (!BT.ok() || BT.dim(1) < 1) return uvms::kBadArray;
        const Py_ssize_t n = BT.dim(1);
        Buffer Bw(w, {6}, false), Blo(lo, {n}, false), Bhi(hi, {n}, false),
            Bstart(curve_start, {n + 1}, false, true), Bthrust(curve_thrust, {-1}, false),
            Bcommand(curve_command, {-1}, false), Bmin(min_command, {n}, false),
            Bmax(max_command, {n}, false), Bf(forces, {n}, true), Bc(commands, {n}, true),
            Bwr(wrench, {6}, true), Bat(at_limit, {n}, true, false, true);
        if (!(Bw.ok() && Blo.ok() && Bhi.ok() && Bstart.ok() && Bthrust.ok() && Bcommand.ok() &&
              Bmin.ok() && Bmax.ok() && Bf.ok() && Bc.ok() && Bwr.ok() && Bat.ok()))
          return uvms::kBadArray;
        // the tables: starts from 0, non-decreasing, to the table length; each curve
        // empty (none) or of 2 points at least
        const std::int64_t* s = Bstart.ints();
        const Py_ssize_t points = Bthrust.dim(0);
        if (Bcommand.dim(0) != points || s[0] != 0 || s[n] != points) return uvms::kBadArray;
        for (Py_ssize_t k = 0; k < n; ++k) {
          const std::int64_t size = s[k + 1] - s[k];
          if (size < 0 || size == 1) return uvms::kBadArray;
        }
        if (!(regularization > 0.0) || pivot_passes < 0) return uvms::kBadArray;
        const uvms::allocation::Curves curves{s, Bthrust.data(), Bcommand.data(), Bmin.data(),
                                              Bmax.data()};
        nb::gil_scoped_release release;
        return uvms::allocation::allocate(static_cast<int>(n), BT.data(), Bw.data(), Blo.data(),
                                          Bhi.data(), regularization, pivot_passes, curves,
                                          Bf.data(), Bc.data(), Bwr.data(), Bat.bytes());
      },
      "Thruster forces for a wrench (allocation.hpp): T (6, n), w (6,), force limits lo, hi "
      "(n,), the relative regularization, the block-pivoting pass limit, the inverse thrust "
      "curves (starts (n + 1,) int64, thrusts, commands) and command limits (n,), into "
      "forces, commands (n,), the achieved wrench (6,) and at_limit (n,) int8.");
}
