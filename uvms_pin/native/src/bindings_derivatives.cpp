// The derivative methods of uvms_pin.native._core.Core (derivatives.hpp), in their
// own translation unit so that the two compile in parallel. The same conventions as
// bindings.cpp: arguments read through NumPy's C API (buffer.hpp), outputs
// caller-owned, a status code returned, the GIL released while computing.
#include <cmath>

#include <nanobind/nanobind.h>

#include "buffer.hpp"
#include "core.hpp"
#include "derivatives.hpp"
#include "step_derivatives.hpp"

namespace nb = nanobind;
using uvms::Core;
using uvms_bindings::Buffer;
using Deriv = uvms::Derivatives<double>;

void bind_derivatives(nb::class_<Core>& core) {
  core.def(
          "inverse_derivatives",
          [](Core& c, nb::handle q, nb::handle v, nb::handle a, nb::handle dq,
             nb::handle dv) -> int {
            const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
            Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Ba(a, {nv}, false),
                Bdq(dq, {nv, nv}, true), Bdv(dv, {nv, nv}, true);
            if (!(Bq.ok() && Bv.ok() && Ba.ok() && Bdq.ok() && Bdv.ok())) return uvms::kBadArray;
            nb::gil_scoped_release release;
            Core::Lease ws(c);
            return Deriv::inverse(c.model(), c.hydro(), *ws, Bq.data(), Bv.data(), Ba.data(),
                                  Bdq.data(), Bdv.data());
          },
          "dtau/dq (tangent) and dtau/dv of the RNEA at (q, v, a) into dq, dv (nv, nv).")
      .def(
          "terms_derivatives",
          [](Core& c, nb::handle q, nb::handle v, nb::handle a, nb::handle dq,
             nb::handle dv) -> int {
            const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
            Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Ba(a, {nv}, false),
                Bdq(dq, {4, nv, nv}, true), Bdv(dv, {4, nv, nv}, true);
            if (!(Bq.ok() && Bv.ok() && Ba.ok() && Bdq.ok() && Bdv.ok())) return uvms::kBadArray;
            nb::gil_scoped_release release;
            Core::Lease ws(c);
            return Deriv::terms(c.model(), c.hydro(), *ws, Bq.data(), Bv.data(), Ba.data(),
                                Bdq.data(), Bdv.data());
          },
          "d/dq (tangent) and d/dv of the applied generalized forces added mass, drag, "
          "buoyancy, gravity at (q, v, a) into dq, dv (4, nv, nv).")
      .def(
          "forward_derivatives",
          [](Core& c, nb::handle q, nb::handle v, nb::handle tau, nb::handle a, nb::handle dq,
             nb::handle dv, nb::handle dtau) -> int {
            const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
            Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Bt(tau, {nv}, false),
                Ba(a, {nv}, true), Bdq(dq, {nv, nv}, true), Bdv(dv, {nv, nv}, true),
                Bdt(dtau, {nv, nv}, true);
            if (!(Bq.ok() && Bv.ok() && Bt.ok() && Ba.ok() && Bdq.ok() && Bdv.ok() && Bdt.ok()))
              return uvms::kBadArray;
            nb::gil_scoped_release release;
            Core::Lease ws(c);
            return Deriv::forward(c.model(), c.hydro(), *ws, Bq.data(), Bv.data(), Bt.data(),
                                  Ba.data(), Bdq.data(), Bdv.data(), Bdt.data());
          },
          "a = ABA(q, v, tau) into a, and da/dq (tangent), da/dv, da/dtau = M^-1 into dq, "
          "dv, dtau (nv, nv).")
      .def(
          "step_derivatives",
          [](Core& c, nb::handle q, nb::handle v, nb::handle tau, double h,
             nb::handle coefficients, nb::handle q_next, nb::handle v_next,
             nb::handle D) -> int {
            const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
            Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Bt(tau, {nv}, false),
                Bc(coefficients, {uvms::StepDerivatives::kCoefficients}, false),
                Bqn(q_next, {nq}, true), Bvn(v_next, {nv}, true), BD(D, {2 * nv, 3 * nv}, true);
            if (!(Bq.ok() && Bv.ok() && Bt.ok() && Bc.ok() && Bqn.ok() && Bvn.ok() && BD.ok()) ||
                !(std::isfinite(h) && h > 0.0))
              return uvms::kBadArray;
            nb::gil_scoped_release release;
            Core::Lease ws(c);
            return uvms::StepDerivatives::rkmk4(c.model(), c.hydro(), *ws, Bq.data(), Bv.data(),
                                                Bt.data(), h, Bc.data(), Bqn.data(), Bvn.data(),
                                                BD.data());
          },
          "One RKMK4 step of size h from (q, v) with tau held (step_derivatives.hpp): q_next, "
          "v_next, and D = [A | B] (2 nv, 3 nv), with the Bernoulli series' coefficients "
          "(64,).");
}
