// The Python module uvms_pin.native._core (nanobind): one class, Core, and the thrust
// allocation (bindings_allocation.cpp).
//
// The hot methods take plain Python objects and read them through NumPy's C API
// (buffer.hpp), accepting exactly a numpy.ndarray (no subclass: a masked array's data
// would be read without its mask) of float64, C-contiguous and aligned, of the
// expected shape; anything else returns kBadArray and the Python layer
// (uvms_pin/dynamics/fast.py) converts or refuses it with the project's errors.
// Outputs are caller-owned writeable arrays, checked the same way. Every call
// releases the GIL while it computes.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/tuple.h>

#define UVMS_IMPORT_NUMPY  // the one translation unit that imports NumPy's C API table
#include "bindings_record.hpp"  // the recording methods, in this translation unit
#include "bindings_stepper.hpp"
#include "buffer.hpp"
#include "core.hpp"

void bind_derivatives(nanobind::class_<uvms::Core>& core);  // bindings_derivatives.cpp
void bind_allocation(nanobind::module_& m);                 // bindings_allocation.cpp

namespace nb = nanobind;

namespace {

using uvms_bindings::Buffer;
using uvms_bindings::read_limits;
using uvms_bindings::read_motion;
using uvms_bindings::g_ndarray_type;

using DoubleArray = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
using IntArray = nb::ndarray<const std::int64_t, nb::c_contig, nb::device::cpu>;

std::size_t count(const DoubleArray& a) { return a.size(); }

void need(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("internal: compiled core arrays: " + what);
}

uvms::HydroModel<double> build_hydro(const uvms::Model& model, nb::tuple flags,
                                     const DoubleArray& current, const DoubleArray& added_mass,
                                     const IntArray& has_added_mass, const DoubleArray& buoyancy,
                                     const DoubleArray& buoyancy_moment, const DoubleArray& weight,
                                     const DoubleArray& weight_moment, const IntArray& strip_start,
                                     const DoubleArray& strips, const IntArray& line_start,
                                     const DoubleArray& lines, const IntArray& damping_joint,
                                     const DoubleArray& damping_placement,
                                     const IntArray& damping_identity,
                                     const DoubleArray& damping_matrices) {
  const std::size_t nj = static_cast<std::size_t>(model.njoints);
  uvms::HydroModel<double> hm;
  need(nb::len(flags) == 4, "flags");
  hm.flags.added_mass = nb::cast<bool>(flags[0]);
  hm.flags.drag = nb::cast<bool>(flags[1]);
  hm.flags.buoyancy = nb::cast<bool>(flags[2]);
  hm.flags.gravity = nb::cast<bool>(flags[3]);
  need(count(current) == 3, "current");
  hm.current_W = Eigen::Vector3d(current.data()[0], current.data()[1], current.data()[2]);
  hm.has_current = !hm.current_W.isZero(0.0);
  need(count(added_mass) == 36 * nj && has_added_mass.size() == nj && count(buoyancy) == nj &&
           count(buoyancy_moment) == 3 * nj && count(weight) == nj &&
           count(weight_moment) == 3 * nj && strip_start.size() == nj + 1 &&
           line_start.size() == nj + 1,
       "per-joint sizes");
  const std::size_t n_strips = count(strips) / 13, n_lines = count(lines) / 15;
  need(count(strips) == 13 * n_strips && count(lines) == 15 * n_lines, "strip/line rows");
  need(strip_start.data()[0] == 0 && static_cast<std::size_t>(strip_start.data()[nj]) == n_strips &&
           line_start.data()[0] == 0 && static_cast<std::size_t>(line_start.data()[nj]) == n_lines,
       "strip/line starts");
  hm.joints.resize(nj);
  for (std::size_t j = 0; j < nj; ++j) {
    auto& jh = hm.joints[j];
    jh.has_added_mass = has_added_mass.data()[j] != 0;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) jh.added_mass(r, c) = added_mass.data()[36 * j + 6 * r + c];
    jh.buoyancy = buoyancy.data()[j];
    jh.weight = weight.data()[j];
    for (int r = 0; r < 3; ++r) {
      jh.buoyancy_moment[r] = buoyancy_moment.data()[3 * j + r];
      jh.weight_moment[r] = weight_moment.data()[3 * j + r];
    }
    jh.strip_begin = static_cast<int>(strip_start.data()[j]);
    jh.strip_end = static_cast<int>(strip_start.data()[j + 1]);
    jh.line_begin = static_cast<int>(line_start.data()[j]);
    jh.line_end = static_cast<int>(line_start.data()[j + 1]);
    need(jh.strip_begin <= jh.strip_end && jh.line_begin <= jh.line_end, "starts not sorted");
  }
  auto& s = hm.strips;
  for (std::size_t k = 0; k < n_strips; ++k) {
    const double* r = strips.data() + 13 * k;
    s.rx.push_back(r[0]); s.ry.push_back(r[1]); s.rz.push_back(r[2]);
    s.ex.push_back(r[3]); s.ey.push_back(r[4]); s.ez.push_back(r[5]);
    s.mx.push_back(r[6]); s.my.push_back(r[7]); s.mz.push_back(r[8]);
    s.alpha.push_back(r[9]); s.beta.push_back(r[10]); s.coef.push_back(r[11]);
    s.scale.push_back(r[12]);
  }
  for (std::size_t k = 0; k < n_lines; ++k) {
    const double* r = lines.data() + 15 * k;
    uvms::Line<double> l;
    l.n = Eigen::Vector3d(r[0], r[1], r[2]);
    l.cn = Eigen::Vector3d(r[3], r[4], r[5]);
    l.an = Eigen::Vector3d(r[6], r[7], r[8]);
    l.cn_moment = Eigen::Vector3d(r[9], r[10], r[11]);
    l.h = r[12];
    l.k = r[13];
    l.scale = r[14];
    hm.lines.push_back(l);
  }
  const std::size_t nd = damping_joint.size();
  need(count(damping_placement) == 12 * nd && damping_identity.size() == nd &&
           count(damping_matrices) == 108 * nd,
       "damping sizes");
  for (std::size_t k = 0; k < nd; ++k) {
    const std::int64_t j = damping_joint.data()[k];
    need(j >= 1 && static_cast<std::size_t>(j) < nj, "damping joint");
    uvms::DampingLaw<double> d;
    const double* P = damping_placement.data() + 12 * k;
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = P[3 * r + c];
    d.jMl = pinocchio::SE3(R, Eigen::Vector3d(P[9], P[10], P[11]));
    d.identity = damping_identity.data()[k] != 0;
    const double* D = damping_matrices.data() + 108 * k;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        d.linear(r, c) = D[6 * r + c];
        d.quadratic(r, c) = D[36 + 6 * r + c];
        d.forward(r, c) = D[72 + 6 * r + c];
      }
    hm.joints[static_cast<std::size_t>(j)].damping.push_back(d);
  }
  return hm;
}

using uvms::Core;
using uvms::kBadArray;

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "uvms-pin's compiled core: Featherstone's recursions with the fluid inside "
            "(uvms_pin/native/src), one Core per model.";
  if (_import_array() < 0) throw nb::python_error();  // NumPy's C API (buffer.hpp)
  g_ndarray_type = nb::module_::import_("numpy").attr("ndarray").inc_ref().ptr();
  // cores cached by their users (functools.cache, module globals) live until the
  // interpreter exits, after nanobind has started to tear down: not leaks
  nb::set_leak_warnings(false);
  m.attr("ABI_VERSION") = 3;
  m.attr("STATUS") = nb::make_tuple("OK", "BAD_STATE", "NOT_POSITIVE_DEFINITE", "DIVERGED",
                                    "NOT_FINITE", "BAD_ARRAY", "JOINT_LIMIT",
                                    "STAGE_ROTATION");

  nb::class_<Core> core(m, "Core");
  core
      .def(
          "__init__",
          [](Core* self, int n_joints, const nb::ndarray<const int, nb::c_contig>& parents,
             const nb::ndarray<const int, nb::c_contig>& codes, const DoubleArray& axes,
             const DoubleArray& placements, const DoubleArray& inertias,
             const DoubleArray& armature, int nv, nb::tuple flags, const DoubleArray& current,
             const DoubleArray& added_mass, const IntArray& has_added_mass,
             const DoubleArray& buoyancy, const DoubleArray& buoyancy_moment,
             const DoubleArray& weight, const DoubleArray& weight_moment,
             const IntArray& strip_start, const DoubleArray& strips, const IntArray& line_start,
             const DoubleArray& lines, const IntArray& damping_joint,
             const DoubleArray& damping_placement, const IntArray& damping_identity,
             const DoubleArray& damping_matrices) {
            const std::size_t nj = static_cast<std::size_t>(n_joints);
            need(parents.size() == nj && codes.size() == nj && count(axes) == 3 * nj &&
                     count(placements) == 12 * nj && count(inertias) == 10 * nj &&
                     count(armature) == static_cast<std::size_t>(nv),
                 "model sizes");
            uvms::Model model =
                uvms::build_model(n_joints, parents.data(), codes.data(), axes.data(),
                                  placements.data(), inertias.data(), armature.data(), nv);
            auto hm = build_hydro(model, flags, current, added_mass, has_added_mass, buoyancy,
                                  buoyancy_moment, weight, weight_moment, strip_start, strips,
                                  line_start, lines, damping_joint, damping_placement,
                                  damping_identity, damping_matrices);
            new (self) Core(std::move(model), std::move(hm));
          })
      .def_prop_ro("nq", [](const Core& c) { return c.model().nq; })
      .def_prop_ro("nv", [](const Core& c) { return c.model().nv; })
      .def_prop_ro("njoints", [](const Core& c) { return c.model().njoints; })
      .def("forward",
           [](Core& c, nb::handle q, nb::handle v, nb::handle tau, nb::handle out) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Bt(tau, {nv}, false),
                 Bo(out, {nv}, true);
             if (!(Bq.ok() && Bv.ok() && Bt.ok() && Bo.ok())) return kBadArray;
             nb::gil_scoped_release release;
             return c.forward(Bq.data(), Bv.data(), Bt.data(), Bo.data());
           },
           "a = M^-1 (tau - h) by ABA into out; returns a status code.")
      .def("inverse",
           [](Core& c, nb::handle q, nb::handle v, nb::handle a, nb::handle out) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Ba(a, {nv}, false),
                 Bo(out, {nv}, true);
             if (!(Bq.ok() && Bv.ok() && Ba.ok() && Bo.ok())) return kBadArray;
             nb::gil_scoped_release release;
             return c.inverse(Bq.data(), Bv.data(), Ba.data(), Bo.data());
           },
           "tau = M a + h by RNEA into out; returns a status code.")
      .def("terms",
           [](Core& c, nb::handle q, nb::handle v, nb::handle a, nb::handle tau,
              nb::handle Q) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Ba(a, {nv}, false),
                 Bt(tau, {nv}, true), BQ(Q, {5, nv}, true);
             if (!(Bq.ok() && Bv.ok() && Ba.ok() && Bt.ok() && BQ.ok())) return kBadArray;
             nb::gil_scoped_release release;
             return c.inverse(Bq.data(), Bv.data(), Ba.data(), Bt.data(), BQ.data());
           },
           "RNEA into tau with the per-term generalized forces in Q (5, nv): added mass, "
           "drag, buoyancy, gravity (applied sign) and the rigid M_RB a + C_RB v.")
      .def("bias",
           [](Core& c, nb::handle q, nb::handle v, nb::handle out) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Bo(out, {nv}, true);
             if (!(Bq.ok() && Bv.ok() && Bo.ok())) return kBadArray;
             nb::gil_scoped_release release;
             return c.bias(Bq.data(), Bv.data(), Bo.data());
           },
           "h(q, v) (RNEA at zero acceleration) into out.")
      .def("mass_matrix",
           [](Core& c, nb::handle q, nb::handle out, bool rigid, bool added) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer Bq(q, {nq}, false), Bo(out, {nv, nv}, true);
             if (!(Bq.ok() && Bo.ok())) return kBadArray;
             nb::gil_scoped_release release;
             return c.mass_matrix(Bq.data(), Bo.data(), rigid, added);
           },
           nb::arg("q"), nb::arg("out"), nb::arg("rigid") = true, nb::arg("added") = true,
           "M by CRBA (rigid and/or added part) into out (nv, nv).")
      .def("hybrid",
           [](Core& c, nb::handle q, nb::handle v, nb::handle a_joints, nb::handle thrust,
              nb::handle a, nb::handle tau) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer Bq(q, {nq}, false), Bv(v, {nv}, false), Bj(a_joints, {nv - 6}, false),
                 Bt(thrust, {6}, false), Ba(a, {nv}, true), Bo(tau, {nv}, true);
             if (!(Bq.ok() && Bv.ok() && Bj.ok() && Bt.ok() && Ba.ok() && Bo.ok()))
               return kBadArray;
             nb::gil_scoped_release release;
             return c.hybrid(Bq.data(), Bv.data(), Bj.data(), Bt.data(), Ba.data(), Bo.data());
           },
           "Partial dynamics (vehicle free under thrust, joint accelerations given) by the "
           "hybrid articulated-body algorithm: a and tau.")
      .def("integrate",
           [](Core& c, nb::handle q, nb::handle dv, nb::handle out) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer Bq(q, {nq}, false), Bd(dv, {nv}, false), Bo(out, {nq}, true);
             if (!(Bq.ok() && Bd.ok() && Bo.ok())) return kBadArray;
             nb::gil_scoped_release release;
             return c.integrate(Bq.data(), Bd.data(), Bo.data());
           },
           "q (+) dv (Pinocchio's integrate) into out.")
      .def("forward_batch",
           [](Core& c, nb::handle Q, nb::handle V, nb::handle X, nb::handle out,
              nb::handle status, int threads, bool inverse) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer BQ(Q, {-1, nq}, false);
             if (!BQ.ok()) return kBadArray;
             const Py_ssize_t n = BQ.dim(0);
             Buffer BV(V, {n, nv}, false), BX(X, {n, nv}, false), Bo(out, {n, nv}, true),
                 Bs(status, {n}, true, true);
             if (!(BV.ok() && BX.ok() && Bo.ok() && Bs.ok())) return kBadArray;
             nb::gil_scoped_release release;
             const double *q = BQ.data(), *v = BV.data(), *x = BX.data();
             double* o = Bo.data();
             std::int64_t* s = Bs.ints();
             c.parallel_rows(n, threads, [&](Core::WS& ws, long k) {
               s[k] = inverse ? Core::Alg::inverse(c.model(), c.hydro(), ws, q + k * nq,
                                                   v + k * nv, x + k * nv, o + k * nv)
                              : Core::Alg::forward(c.model(), c.hydro(), ws, q + k * nq,
                                                   v + k * nv, x + k * nv, o + k * nv);
             });
             return uvms::kOk;
           },
           "forward (or inverse) dynamics of the rows of Q, V, X on `threads` threads.")
      .def("terms_batch",
           [](Core& c, nb::handle Q, nb::handle V, nb::handle M, nb::handle H,
              nb::handle status, int threads) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer BQ(Q, {-1, nq}, false);
             if (!BQ.ok()) return kBadArray;
             const Py_ssize_t n = BQ.dim(0);
             Buffer BV(V, {n, nv}, false), BM(M, {n, nv, nv}, true), BH(H, {n, nv}, true),
                 Bs(status, {n}, true, true);
             if (!(BV.ok() && BM.ok() && BH.ok() && Bs.ok())) return kBadArray;
             nb::gil_scoped_release release;
             const double *q = BQ.data(), *v = BV.data();
             double *Mo = BM.data(), *Ho = BH.data();
             std::int64_t* s = Bs.ints();
             c.parallel_rows(n, threads, [&](Core::WS& ws, long k) {
               int st = Core::Alg::mass_matrix(c.model(), c.hydro(), ws, q + k * nq,
                                               Mo + k * nv * nv, true, true);
               if (st == uvms::kOk)
                 st = Core::Alg::inverse(c.model(), c.hydro(), ws, q + k * nq, v + k * nv,
                                         ws.zeros.data(), Ho + k * nv);
               s[k] = st;
             });
             return uvms::kOk;
           },
           "M and h of the rows of Q, V on `threads` threads.")
      .def("rk4_run",
           [](Core& c, nb::handle q, nb::handle v, long step0, double h, long n_steps,
              nb::handle tau, nb::handle thrust, nb::handle times, nb::handle points,
              double max_speed, nb::handle lower, nb::handle upper, nb::handle events,
              int limit_mode) -> std::tuple<int, long> {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv, nd = nv - 6;
             Buffer Bq(q, {nq}, true), Bv(v, {nv}, true), Bt(tau, {nv}, false),
                 Bh(thrust, {6}, false), Bti(times, {-1}, false), Bp(points, {-1, nd}, false);
             uvms::JointMotion motion;
             uvms::JointLimits limits;
             if (!(Bq.ok() && Bv.ok() && Bt.ok() && Bh.ok() && Bti.ok() && Bp.ok() &&
                   read_motion(Bti, Bp, static_cast<int>(nd), motion) &&
                   read_limits(lower, upper, events, n_steps, nd, limit_mode, motion, limits)))
               return {kBadArray, 0};
             long done = 0;
             nb::gil_scoped_release release;
             const int status = c.rk4_run(Bq.data(), Bv.data(), step0, h, n_steps, Bt.data(),
                                          Bh.data(), motion, max_speed, done, limits);
             return {status, done};
           },
           nb::arg("q"), nb::arg("v"), nb::arg("step0"), nb::arg("h"), nb::arg("n_steps"),
           nb::arg("tau"), nb::arg("thrust"), nb::arg("times"), nb::arg("points"),
           nb::arg("max_speed"), nb::arg("lower") = nb::none(), nb::arg("upper") = nb::none(),
           nb::arg("events") = nb::none(), nb::arg("limit_mode") = 0,
           "n_steps RKMK4 steps in place from (q, v) at t = step0 h: (status, steps done); "
           "joint limits (free dynamics) with lower, upper, an int8 events array "
           "(n_steps, nv - 6) and limit_mode 0 ignore, 1 stop, 2 error.")
      .def("joint_limit_stop",
           [](Core& c, nb::handle q, nb::handle v, nb::handle lower, nb::handle upper,
              nb::handle events) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv, nd = nv - 6;
             Buffer Bq(q, {nq}, true), Bv(v, {nv}, true), Bl(lower, {nd}, false),
                 Bu(upper, {nd}, false), Be(events, {nd}, true, false, true);
             if (!(Bq.ok() && Bv.ok() && Bl.ok() && Bu.ok() && Be.ok())) return kBadArray;
             nb::gil_scoped_release release;
             return c.joint_limit_stop(Bq.data(), Bv.data(), Bl.data(), Bu.data(), Be.bytes());
           },
           "The inelastic joint stop of the stepper, once, in place (q, v, events).")
      .def("rollout",
           [](Core& c, nb::handle Q0, nb::handle V0, nb::handle TAU, double h, long n_steps,
              double max_speed, nb::handle Qout, nb::handle Vout, nb::handle status,
              nb::handle done, int threads) -> int {
             const Py_ssize_t nq = c.model().nq, nv = c.model().nv;
             Buffer BQ(Q0, {-1, nq}, false);
             if (!BQ.ok()) return kBadArray;
             const Py_ssize_t n = BQ.dim(0), steps = n_steps;
             Buffer BV(V0, {n, nv}, false), BT(TAU, {n, nv}, false),
                 BQo(Qout, {n, steps + 1, nq}, true), BVo(Vout, {n, steps + 1, nv}, true),
                 Bs(status, {n}, true, true), Bd(done, {n}, true, true);
             if (!(BV.ok() && BT.ok() && BQo.ok() && BVo.ok() && Bs.ok() && Bd.ok()))
               return kBadArray;
             nb::gil_scoped_release release;
             const double *q0 = BQ.data(), *v0 = BV.data(), *tau = BT.data();
             double *qo = BQo.data(), *vo = BVo.data();
             std::int64_t *s = Bs.ints(), *d = Bd.ints();
             const uvms::JointMotion none;
             const double zero6[6] = {0, 0, 0, 0, 0, 0};
             c.parallel_rows(n, threads, [&](Core::WS& ws, long k) {
               double* qk = qo + k * (steps + 1) * nq;
               double* vk = vo + k * (steps + 1) * nv;
               std::memcpy(qk, q0 + k * nq, sizeof(double) * nq);
               std::memcpy(vk, v0 + k * nv, sizeof(double) * nv);
               uvms::Stepper stepper(c.model(), c.hydro(), ws, none, tau + k * nv, zero6);
               long step = 0;
               int st = uvms::kOk;
               for (; step < steps; ++step) {
                 std::memcpy(qk + (step + 1) * nq, qk + step * nq, sizeof(double) * nq);
                 std::memcpy(vk + (step + 1) * nv, vk + step * nv, sizeof(double) * nv);
                 long one = 0;
                 st = stepper.run(qk + (step + 1) * nq, vk + (step + 1) * nv, step, h, 1,
                                  max_speed, one);
                 if (st != uvms::kOk) break;
               }
               s[k] = st;
               d[k] = step;
             });
             return uvms::kOk;
           },
           "B independent RK4 runs under constant generalized forces, every step recorded.");
  bind_derivatives(core);
  bind_allocation(m);
  uvms_bindings::bind_record(core);
}
