// The recording methods of uvms_pin.native._core.Core (record.hpp), bound by
// bindings.cpp, which includes this header: one translation unit with the other Core
// methods, so that the recursions they call are instantiated and compiled once (a
// translation unit of its own compiled them again: 2-3 minutes of g++ -O3 more on a
// fresh install). The same conventions as bindings.cpp: arguments read through NumPy's
// C API (buffer.hpp), outputs caller-owned, a status code returned, the GIL released
// while computing.
#pragma once

#include <cstdint>
#include <tuple>

#include <nanobind/nanobind.h>
#include <nanobind/stl/tuple.h>

#include "bindings_stepper.hpp"
#include "buffer.hpp"
#include "core.hpp"
#include "record.hpp"

namespace uvms_bindings {

using uvms::Core;

inline void bind_record(nb::class_<Core>& core) {
  core.def(
      "rk4_record",
      [](Core& c, nb::handle q, nb::handle v, long step0, double h, long n_steps,
         nb::handle tau, nb::handle thrust, nb::handle times, nb::handle points,
         double max_speed, nb::handle lower, nb::handle upper, nb::handle events,
         int limit_mode, long every, long last, nb::handle Qs, nb::handle Vs, nb::handle As,
         nb::handle known) -> std::tuple<int, long, long> {
        const Py_ssize_t nq = c.model().nq, nv = c.model().nv, nd = nv - 6;
        Buffer Bq(q, {nq}, true), Bv(v, {nv}, true), Bt(tau, {nv}, false),
            Bh(thrust, {6}, false), Bti(times, {-1}, false), Bp(points, {-1, nd}, false),
            BQ(Qs, {-1, nq}, true);
        if (!(Bq.ok() && Bv.ok() && Bt.ok() && Bh.ok() && Bti.ok() && Bp.ok() && BQ.ok()) ||
            every < 1 || n_steps < 0)
          return {uvms::kBadArray, 0, 0};
        const Py_ssize_t cap = BQ.dim(0);
        Buffer BV(Vs, {cap, nv}, true), BA(As, {cap, nv}, true),
            Bk(known, {cap}, true, false, true);
        uvms::JointMotion motion;
        uvms::JointLimits limits;
        if (!(BV.ok() && BA.ok() && Bk.ok() && read_motion(Bti, Bp, static_cast<int>(nd), motion) &&
              read_limits(lower, upper, events, n_steps, nd, limit_mode, motion, limits)))
          return {uvms::kBadArray, 0, 0};
        long done = 0, recorded = 0;
        nb::gil_scoped_release release;
        const int status = uvms::rk4_record(c, Bq.data(), Bv.data(), step0, h, n_steps,
                                            Bt.data(), Bh.data(), motion, max_speed, limits,
                                            every, last, cap, BQ.data(), BV.data(), BA.data(),
                                            Bk.bytes(), done, recorded);
        return {status, done, recorded};
      },
      nb::arg("q"), nb::arg("v"), nb::arg("step0"), nb::arg("h"), nb::arg("n_steps"),
      nb::arg("tau"), nb::arg("thrust"), nb::arg("times"), nb::arg("points"),
      nb::arg("max_speed"), nb::arg("lower"), nb::arg("upper"), nb::arg("events"),
      nb::arg("limit_mode"), nb::arg("every"), nb::arg("last"), nb::arg("Qs"), nb::arg("Vs"),
      nb::arg("As"), nb::arg("known"),
      "rk4_run's steps keeping the states after the steps ending at a multiple of `every` "
      "(or at `last`) in Qs, Vs, and their accelerations in As where known (int8) is 1: "
      "(status, steps done, rows recorded).");
  core.def(
      "record_batch",
      [](Core& c, nb::handle T, nb::handle Q, nb::handle V, nb::handle A, nb::handle known,
         nb::handle TAU, nb::handle times, nb::handle points, nb::handle TAUout, nb::handle F,
         nb::handle KE, nb::handle PE, nb::handle status, int threads) -> int {
        const Py_ssize_t nq = c.model().nq, nv = c.model().nv, nd = nv - 6;
        Buffer BT(T, {-1}, false);
        if (!BT.ok()) return uvms::kBadArray;
        const Py_ssize_t n = BT.dim(0);
        Buffer BQ(Q, {n, nq}, false), BV(V, {n, nv}, false), BA(A, {n, nv}, true),
            Bk(known, {n}, false, false, true), Btau(TAU, {-1, nv}, false),
            Bti(times, {-1}, false), Bp(points, {-1, nd}, false), Bo(TAUout, {n, nv}, true),
            BF(F, {n, 4, nv}, true), BK(KE, {n}, true), BP(PE, {n}, true),
            Bs(status, {n}, true, true);
        uvms::JointMotion motion;
        if (!(BQ.ok() && BV.ok() && BA.ok() && Bk.ok() && Btau.ok() && Bti.ok() && Bp.ok() &&
              Bo.ok() && BF.ok() && BK.ok() && BP.ok() && Bs.ok() &&
              (Btau.dim(0) == n || Btau.dim(0) == 1) &&
              read_motion(Bti, Bp, static_cast<int>(nd), motion)))
          return uvms::kBadArray;
        const Py_ssize_t tau_stride = Btau.dim(0) == 1 ? 0 : nv;  // one row: for every state
        nb::gil_scoped_release release;
        const double *t = BT.data(), *q = BQ.data(), *v = BV.data(), *tau = Btau.data();
        double *a = BA.data(), *to = Bo.data(), *f = BF.data(), *ke = BK.data(),
               *pe = BP.data();
        const std::int8_t* k_in = Bk.bytes();
        std::int64_t* s = Bs.ints();
        c.parallel_rows(n, threads, [&](Core::WS& ws, long k) {
          s[k] = uvms::record_sample(c.model(), c.hydro(), ws, motion, t[k], q + k * nq,
                                     v + k * nv, tau + k * tau_stride, k_in[k] != 0, a + k * nv,
                                     to + k * nv, f + k * 4 * nv, ke[k], pe[k]);
        });
        return uvms::kOk;
      },
      "The sample quantities of the rows (t, q, v): a (read where known is 1), tau, the "
      "per-term forces F (N, 4, nv), the kinetic and potential energies, on `threads` "
      "threads; TAU (N or 1, nv) the applied force (one row: the same for every state), or "
      "with a motion (times, points) the thrust in its first 6 columns.");
}

}  // namespace uvms_bindings
