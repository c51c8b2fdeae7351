// The RKMK4 stepper of uvms_pin/sim/integrators.py (rkmk4_step) in compiled code.
//
// Free dynamics under a constant generalized force, or the paper's study: the
// joints follow a prescribed motion (quintic waypoints of uvms_pin.sim.motion, or
// the piecewise cubic of uvms_pin.sim.sampled_motion) and the vehicle the hybrid
// dynamics under a constant thrust. Step for step the arithmetic of the Python
// loop (tests/sim/test_compiled_stepper.py compares them).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/spatial/explog.hpp>

#include "recursions.hpp"

namespace uvms {

// A prescribed joint motion: quintic waypoints (one row of `points` per time) or a
// piecewise cubic (4 coefficient rows per interval between the breaks `times`).
struct JointMotion {
  const double* times = nullptr;
  const double* points = nullptr;  // row-major, nd columns
  int n_times = 0, n_rows = 0, nd = 0;
  bool empty() const { return n_times == 0; }
  bool quintic() const { return n_rows == n_times; }

  // Index k with times[k] <= t < times[k + 1] (numpy's searchsorted(side="right") - 1).
  int interval(double t) const {
    return static_cast<int>(std::upper_bound(times, times + n_times, t) - times) - 1;
  }

  void at(double t, double* pos, double* vel, double* acc) const {
    if (quintic()) {
      if (t <= times[0] || t >= times[n_times - 1]) {
        const int row = t <= times[0] ? 0 : n_times - 1;
        for (int j = 0; j < nd; ++j) {
          pos[j] = points[row * nd + j];
          vel[j] = 0.0;
          acc[j] = 0.0;
        }
        return;
      }
      const int k = interval(t);
      const double t0 = times[k], t1 = times[k + 1];
      const double T = t1 - t0;
      const double s = (t - t0) / T;
      const double s2 = s * s;
      const double p = s2 * s * (10.0 - 15.0 * s + 6.0 * s2);
      const double dp = 30.0 * s2 * (1.0 - 2.0 * s + s2);
      const double ddp = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2);
      for (int j = 0; j < nd; ++j) {
        const double delta = points[(k + 1) * nd + j] - points[k * nd + j];
        pos[j] = points[k * nd + j] + p * delta;
        vel[j] = dp / T * delta;
        acc[j] = ddp / (T * T) * delta;
      }
      return;
    }
    const int last = n_times - 1;
    auto c = [&](int row, int j) { return points[row * nd + j]; };
    if (t <= times[0] || t >= times[last]) {
      const int i = t <= times[0] ? 0 : last - 1;
      const double s = t <= times[0] ? 0.0 : times[last] - times[last - 1];
      for (int j = 0; j < nd; ++j) {
        pos[j] = ((c(4 * i, j) * s + c(4 * i + 1, j)) * s + c(4 * i + 2, j)) * s + c(4 * i + 3, j);
        vel[j] = 0.0;
        acc[j] = 0.0;
      }
      return;
    }
    const int i = interval(t);
    const double s = t - times[i];
    for (int j = 0; j < nd; ++j) {
      const double c3 = c(4 * i, j), c2 = c(4 * i + 1, j), c1 = c(4 * i + 2, j), c0 = c(4 * i + 3, j);
      pos[j] = ((c3 * s + c2) * s + c1) * s + c0;
      vel[j] = (3.0 * c3 * s + 2.0 * c2) * s + c1;
      acc[j] = 6.0 * c3 * s + 2.0 * c2;
    }
  }
};

// Joint limits of a simulation (uvms_pin/sim/joint_limits.py is the specification):
// lower/upper per joint coordinate (+-inf where none), an int8 event row per step
// (+1 / -1: the step ended beyond the upper / lower limit), and the mode.
struct JointLimits {
  const double* lower = nullptr;
  const double* upper = nullptr;
  std::int8_t* events = nullptr;  // (n_steps, nv - 6)
  int mode = kIGNORE;             // a LimitMode (codes.hpp)
};

struct Stepper {
  using Alg = Algorithms<double>;
  using VectorX = Eigen::VectorXd;
  const Model& model;
  const HydroModel<double>& hm;
  Workspace<double>& ws;
  const JointMotion& motion;
  const double* tau;     // nv, free dynamics
  const double* thrust;  // 6, prescribed motion
  VectorX pos, vel, acc, q1, v1, qs, vs, a1, a2, a3, a4, k1, k2, k3, k4, half, tau_out;
  JointLimits limits;
  Eigen::MatrixXd M;

  Stepper(const Model& m, const HydroModel<double>& h, Workspace<double>& w,
          const JointMotion& mo, const double* tau_, const double* thrust_)
      : model(m), hm(h), ws(w), motion(mo), tau(tau_), thrust(thrust_) {
    const int nq = m.nq, nv = m.nv, nd = nv - 6;
    pos.resize(nd); vel.resize(nd); acc.resize(nd);
    q1.resize(nq); qs.resize(nq);
    for (VectorX* x : {&v1, &vs, &a1, &a2, &a3, &a4, &k1, &k2, &k3, &k4, &half, &tau_out})
      x->resize(nv);
  }

  // Joint part of (q, v) set to the motion at t; its accelerations in acc.
  void constrain(double t, double* q, double* v) {
    motion.at(t, pos.data(), vel.data(), acc.data());
    for (int j = 0; j < motion.nd; ++j) {
      q[7 + j] = pos[j];
      v[6 + j] = vel[j];
    }
  }

  // f(t, q, v): constrain (q, v) in place to the motion (if any), then a.
  int dynamics(double t, double* q, double* v, double* a) {
    if (motion.empty()) return Alg::forward(model, hm, ws, q, v, tau, a);
    constrain(t, q, v);
    return Alg::hybrid(model, hm, ws, q, v, acc.data(), thrust, a, tau_out.data());
  }

  // out = v with the free-flyer block mapped by Jlog6(exp6(theta[:6])).
  static void tangent(const VectorX& theta, const VectorX& v, VectorX& out) {
    out = v;
    const pin::SE3 X = pin::exp6(pin::Motion(theta.head<6>()));
    Eigen::Matrix<double, 6, 6> Jl;
    pin::Jlog6(X, Jl);
    out.head<6>().noalias() = Jl * v.head<6>();
  }

  void integrate(const VectorX& q, const VectorX& dv, VectorX& out) {
    pin::integrate(model, q, dv, out);
  }

  // The inelastic joint stop after one step, in place (uvms_pin/sim/joint_limits.py,
  // stop_at_limits, is the specification):
  //  1. every joint beyond a limit is put on it, its event set to +1 / -1;
  //  2. while some joint on a limit moves outward, for the set S of them the impulse
  //     v -= M^-1 E lambda with (E^T M^-1 E) lambda = E^T v (E the unit columns of S,
  //     M the total mass matrix with added mass at the clamped q) removes their
  //     outward speed and conserves the momentum of every other direction; then
  //     v_j = 0 for j in S (round-off); joints the impulse turned outward join S
  //     (at most nv - 6 passes).
  int stop_at_limits(double* q, double* v, std::int8_t* events) {
    const int nv = model.nv, nd = nv - 6;
    for (int j = 0; j < nd; ++j) {
      const double x = q[7 + j];
      if (x > limits.upper[j]) {
        q[7 + j] = limits.upper[j];
        events[j] = 1;
      } else if (x < limits.lower[j]) {
        q[7 + j] = limits.lower[j];
        events[j] = -1;
      }
    }
    std::vector<int> active;
    std::vector<char> in(static_cast<std::size_t>(nd), 0);
    bool have_m = false;
    Eigen::LLT<Eigen::MatrixXd> llt;
    for (int pass = 0; pass < nd; ++pass) {
      bool grow = false;
      for (int j = 0; j < nd; ++j) {
        const double r = v[6 + j];
        if (!in[j] && ((q[7 + j] >= limits.upper[j] && r > 0.0) ||
                       (q[7 + j] <= limits.lower[j] && r < 0.0))) {
          in[j] = 1;
          active.push_back(6 + j);
          grow = true;
        }
      }
      if (!grow) break;
      if (!have_m) {
        M.resize(nv, nv);
        const int status = Algorithms<double>::mass_matrix(model, hm, ws, q, M.data());
        if (status != kOK) return status;
        llt.compute(M);  // M is symmetric: row- and column-major storage agree
        if (llt.info() != Eigen::Success) return kNOT_POSITIVE_DEFINITE;
        have_m = true;
      }
      const int k = static_cast<int>(active.size());
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(nv, k);
      for (int i = 0; i < k; ++i) E(active[i], i) = 1.0;
      const Eigen::MatrixXd MinvE = llt.solve(E);
      Eigen::MatrixXd A(k, k);
      Eigen::VectorXd b(k);
      for (int i = 0; i < k; ++i) {
        b[i] = v[active[i]];
        for (int m = 0; m < k; ++m) A(i, m) = MinvE(active[i], m);
      }
      const Eigen::VectorXd lambda = A.partialPivLu().solve(b);
      Eigen::Map<VectorX> vm(v, nv);
      vm.noalias() -= MinvE * lambda;
      for (int i = 0; i < k; ++i) v[active[i]] = 0.0;
    }
    return kOK;
  }

  // n_steps RKMK4 steps from (q, v) at t = step0 h, in place; `done` steps done.
  // After each step (q, v) is constrained to the motion and checked (finite, no
  // speed above max_speed) like uvms_pin.sim.simulate's Python loop.
  int run(double* q, double* v, long step0, double h, long n_steps, double max_speed,
          long& done) {
    const int nq = model.nq, nv = model.nv;
    Eigen::Map<VectorX> qm(q, nq), vm(v, nv);
    for (long step = 0; step < n_steps; ++step) {
      done = step;
      const double t = static_cast<double>(step0 + step) * h;
      q1 = qm;
      v1 = vm;
      int status = dynamics(t, q1.data(), v1.data(), a1.data());
      if (status != kOK) return status;
      k1 = h * v1;
      half = 0.5 * k1;
      vs = v1 + 0.5 * h * a1;
      integrate(q1, half, qs);
      status = dynamics(t + 0.5 * h, qs.data(), vs.data(), a2.data());
      if (status != kOK) return status;
      tangent(half, vs, k2);
      k2 *= h;
      half = 0.5 * k2;
      vs = v1 + 0.5 * h * a2;
      integrate(q1, half, qs);
      status = dynamics(t + 0.5 * h, qs.data(), vs.data(), a3.data());
      if (status != kOK) return status;
      tangent(half, vs, k3);
      k3 *= h;
      vs = v1 + h * a3;
      integrate(q1, k3, qs);
      status = dynamics(t + h, qs.data(), vs.data(), a4.data());
      if (status != kOK) return status;
      tangent(k3, vs, k4);
      k4 *= h;
      for (int k = 0; k < nv; ++k) {
        half[k] = (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]) / 6.0;
        vs[k] = v1[k] + h * (a1[k] + 2.0 * a2[k] + 2.0 * a3[k] + a4[k]) / 6.0;
      }
      integrate(q1, half, qs);
      if (!motion.empty())
        constrain(static_cast<double>(step0 + step + 1) * h, qs.data(), vs.data());
      double speed = 0.0;
      for (int k = 0; k < nv; ++k) {
        if (!std::isfinite(vs[k])) return kDIVERGED;
        speed = std::max(speed, std::abs(vs[k]));
      }
      for (int k = 0; k < nq; ++k)
        if (!std::isfinite(qs[k])) return kDIVERGED;
      if (speed > max_speed) return kDIVERGED;
      if (limits.mode != kIGNORE) {
        std::int8_t* events = limits.events + step * (nv - 6);
        if (limits.mode == kERROR) {
          for (int j = 0; j < nv - 6; ++j) {
            if (qs[7 + j] > limits.upper[j] || qs[7 + j] < limits.lower[j]) {
              events[j] = qs[7 + j] > limits.upper[j] ? 1 : -1;
              qm = qs;
              vm = vs;
              return kJOINT_LIMIT;
            }
          }
        } else {
          const int status = stop_at_limits(qs.data(), vs.data(), events);
          if (status != kOK) return status;
        }
      }
      qm = qs;
      vm = vs;
    }
    done = n_steps;
    return kOK;
  }
};

}  // namespace uvms
