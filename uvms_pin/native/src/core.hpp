// One model's compiled core: the Pinocchio model, the fluid's constants per joint,
// and a pool of per-thread workspaces; single calls, batches, RK4 runs and rollouts.
//
// Every public method is an algorithm's entry: it takes ArrayViews (array_view.hpp),
// checks their sizes first (UVMS_CHECK_ARGUMENT_SIZES: kBAD_ARRAY for a wrong one,
// nothing read), then runs. bindings.cpp binds these methods one to one.
//
// Thread safety: the model and the constants are only read; every call takes a
// workspace from the pool (a mutex-guarded free list; a new one is made when all
// are in use) and gives it back, so calls from any number of threads at once are
// safe and give the serial results. Batches split their rows over `threads`
// std::threads, each with its own workspace.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "array_view.hpp"
#include "stepper.hpp"
#include "core_build.hpp"  // after stepper.hpp: the model and the fluid's types

namespace uvms {

class Core {
 public:
  using Alg = Algorithms<double>;
  using WS = Workspace<double>;
  using Run = std::tuple<int, long>;              // (status, steps done)
  using Recording = std::tuple<int, long, long>;  // (status, steps done, rows recorded)

  Core(Model model, HydroModel<double> hm) : model_(std::move(model)), hm_(std::move(hm)) {}
  Core(const ModelArrays& model, const FluidArrays& fluid)
      : Core(build_model(model), HydroModel<double>()) {
    hm_ = build_hydro(model_, fluid);
  }

  const Model& model() const { return model_; }
  const HydroModel<double>& hydro() const { return hm_; }
  int nq() const { return model_.nq; }
  int nv() const { return model_.nv; }
  int njoints() const { return model_.njoints; }

  // A workspace for the duration of one call (returned to the pool on destruction).
  class Lease {
   public:
    explicit Lease(Core& core) : core_(core), ws_(core.acquire()) {}
    ~Lease() { core_.release(std::move(ws_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    WS& operator*() { return *ws_; }

   private:
    Core& core_;
    std::unique_ptr<WS> ws_;
  };

  // ------------------------------------------------------------------ one state
  // a = M^-1 (tau - h) by ABA.
  int forward(In q, In v, In tau, Out a) {
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && tau.is({nv()}) && a.is({nv()}));
    Lease ws(*this);
    return Alg::forward(model_, hm_, *ws, q.data, v.data, tau.data, a.data);
  }
  // tau = M a + h by RNEA.
  int inverse(In q, In v, In a, Out tau) {
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && a.is({nv()}) && tau.is({nv()}));
    Lease ws(*this);
    return Alg::inverse(model_, hm_, *ws, q.data, v.data, a.data, tau.data);
  }
  // The RNEA into tau with the per-term generalized forces in Q (kTermRows, nv).
  int terms(In q, In v, In a, Out tau, Out Q) {
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && a.is({nv()}) && tau.is({nv()}) &&
                              Q.is({kTermRows, nv()}));
    Lease ws(*this);
    return Alg::inverse(model_, hm_, *ws, q.data, v.data, a.data, tau.data, Q.data);
  }
  // h(q, v): the RNEA at zero acceleration.
  int bias(In q, In v, Out h) {
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && h.is({nv()}));
    Lease ws(*this);
    return Alg::inverse(model_, hm_, *ws, q.data, v.data, (*ws).zeros.data(), h.data);
  }
  // M by CRBA, its rigid and/or added part, (nv, nv).
  int mass_matrix(In q, Out M, bool rigid, bool added) {
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && M.is({nv(), nv()}));
    Lease ws(*this);
    return Alg::mass_matrix(model_, hm_, *ws, q.data, M.data, rigid, added);
  }
  // The vehicle free under thrust (6), the joints' accelerations given (nv - 6): a, tau.
  int hybrid(In q, In v, In a_joints, In thrust, Out a, Out tau) {
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && a_joints.is({nv() - 6}) &&
                              thrust.is({6}) && a.is({nv()}) && tau.is({nv()}));
    Lease ws(*this);
    return Alg::hybrid(model_, hm_, *ws, q.data, v.data, a_joints.data, thrust.data, a.data,
                       tau.data);
  }
  // q (+) dv (Pinocchio's integrate).
  int integrate(In q, In dv, Out out) {
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && dv.is({nv()}) && out.is({nq()}));
    Eigen::Map<Eigen::VectorXd> o(out.data, model_.nq);
    pin::integrate(model_, Eigen::Map<const Eigen::VectorXd>(q.data, model_.nq),
                   Eigen::Map<const Eigen::VectorXd>(dv.data, model_.nv), o);
    return kOK;
  }

  // ---------------------------------------------------------------- derivatives
  // (core_derivatives.cpp)
  int inverse_derivatives(In q, In v, In a, Out dtau_dq, Out dtau_dv);
  int terms_derivatives(In q, In v, In a, Out dQ_dq, Out dQ_dv);
  int forward_derivatives(In q, In v, In tau, Out a, Out da_dq, Out da_dv, Out da_dtau);
  int step_derivatives(In q, In v, In tau, double h, In coefficients, Out q_next, Out v_next,
                       Out D);
  // A replay (the joints following the motion (times, points), the vehicle under the
  // constant thrust) of n_steps RKMK4 steps of h from (q, v) at t = 0, in place, with
  // the sensitivities S (12, P) of the vehicle's tangent (dq_b; dv_b) to P parameters:
  // the direction cores' constants (columns core_columns) and the root inertia changes
  // (P_r, 6, 6) (columns root_columns); the states and sensitivities after each step
  // ending at a multiple of `every` or at n_steps into Qs, Vs, DQ, DV (R, 6, P)
  // (sensitivities.hpp, core_sensitivities.cpp). (status, steps done, rows kept).
  Recording replay_sensitivities(Out q, Out v, Out S, double h, long n_steps, In thrust,
                                 In times, In points, double max_speed, In coefficients,
                                 std::vector<Core*> cores, InInts core_columns,
                                 In root_inertias, InInts root_columns, long every, Out Qs,
                                 Out Vs, Out DQ, Out DV);

  // -------------------------------------------------------------------- batches
  // Forward (or inverse) dynamics of the rows of Q (n, nq), V, X (n, nv) into out,
  // each row's status into status (n,).
  int forward_batch(In Q, In V, In X, Out out, OutInts status, int threads, bool inverse) {
    const std::ptrdiff_t n = Q.dim(0), nq_ = nq(), nv_ = nv();
    UVMS_CHECK_ARGUMENT_SIZES(Q.is({-1, nq_}) && V.is({n, nv_}) && X.is({n, nv_}) &&
                              out.is({n, nv_}) && status.is({n}));
    parallel_rows(n, threads, [&](WS& ws, long k) {
      const double *q = Q.data + k * nq_, *v = V.data + k * nv_, *x = X.data + k * nv_;
      double* o = out.data + k * nv_;
      status.data[k] = inverse ? Alg::inverse(model_, hm_, ws, q, v, x, o)
                               : Alg::forward(model_, hm_, ws, q, v, x, o);
    });
    return kOK;
  }
  // M (n, nv, nv) and h (n, nv) of the rows of Q, V.
  int terms_batch(In Q, In V, Out M, Out H, OutInts status, int threads) {
    const std::ptrdiff_t n = Q.dim(0), nq_ = nq(), nv_ = nv();
    UVMS_CHECK_ARGUMENT_SIZES(Q.is({-1, nq_}) && V.is({n, nv_}) && M.is({n, nv_, nv_}) &&
                              H.is({n, nv_}) && status.is({n}));
    parallel_rows(n, threads, [&](WS& ws, long k) {
      int st = Alg::mass_matrix(model_, hm_, ws, Q.data + k * nq_, M.data + k * nv_ * nv_);
      if (st == kOK)
        st = Alg::inverse(model_, hm_, ws, Q.data + k * nq_, V.data + k * nv_, ws.zeros.data(),
                          H.data + k * nv_);
      status.data[k] = st;
    });
    return kOK;
  }

  // ----------------------------------------------------------------- simulation
  // n_steps RKMK4 steps in place from (q, v) at t = step0 h (stepper.hpp): free dynamics
  // under tau (nv) when `times` is empty, else the joints follow the motion (times,
  // points) and the vehicle the hybrid dynamics under thrust (6); joint limits (free
  // dynamics only) with lower, upper (nv - 6), events (n_steps, nv - 6) and a LimitMode.
  Run rk4_run(Out q, Out v, long step0, double h, long n_steps, In tau, In thrust, In times,
              In points, double max_speed, In lower, In upper, OutBytes events, int limit_mode) {
    JointMotion motion;
    JointLimits limits;
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && tau.is({nv()}) && thrust.is({6}) &&
                              read_motion(times, points, motion) &&
                              read_limits(lower, upper, events, n_steps, limit_mode, motion, limits));
    Lease ws(*this);
    Stepper stepper(model_, hm_, *ws, motion, tau.data, thrust.data);
    stepper.limits = limits;
    long done = 0;
    const int status = stepper.run(q.data, v.data, step0, h, n_steps, max_speed, done);
    return {status, done};
  }
  // rk4_run's steps keeping the states after the steps ending at a multiple of `every`
  // (or at `last`) in Qs, Vs, their accelerations in As where known is 1 (record.hpp).
  Recording rk4_record(Out q, Out v, long step0, double h, long n_steps, In tau, In thrust,
                       In times, In points, double max_speed, In lower, In upper,
                       OutBytes events, int limit_mode, long every, long last, Out Qs, Out Vs,
                       Out As, OutBytes known);
  // The sample quantities of the rows (t, q, v) (record.hpp).
  int record_batch(In T, In Q, In V, Out A, InBytes known, In TAU, In times, In points,
                   Out TAU_out, Out F, Out KE, Out PE, OutInts status, int threads);
  // The inelastic joint stop of the stepper, once, in place (q, v, events (nv - 6)).
  int joint_limit_stop(Out q, Out v, In lower, In upper, OutBytes events) {
    const std::ptrdiff_t nd = nv() - 6;
    UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && lower.is({nd}) && upper.is({nd}) &&
                              events.is({nd}));
    Lease ws(*this);
    const JointMotion none;
    Stepper stepper(model_, hm_, *ws, none, nullptr, nullptr);
    stepper.limits.lower = lower.data;
    stepper.limits.upper = upper.data;
    stepper.limits.mode = kSTOP;
    return stepper.stop_at_limits(q.data, v.data, events.data);
  }
  // B independent RK4 runs under constant generalized forces, every step recorded:
  // Q0 (B, nq), V0, TAU (B, nv) into Qout (B, n_steps + 1, nq), Vout (B, n_steps + 1, nv),
  // each run's status and steps done (B,).
  int rollout(In Q0, In V0, In TAU, double h, long n_steps, double max_speed, Out Qout,
              Out Vout, OutInts status, OutInts done, int threads) {
    const std::ptrdiff_t n = Q0.dim(0), nq_ = nq(), nv_ = nv(), rows = n_steps + 1;
    UVMS_CHECK_ARGUMENT_SIZES(n_steps >= 0 && Q0.is({-1, nq_}) && V0.is({n, nv_}) &&
                              TAU.is({n, nv_}) && Qout.is({n, rows, nq_}) &&
                              Vout.is({n, rows, nv_}) && status.is({n}) && done.is({n}));
    const JointMotion none;
    const double zero6[6] = {0, 0, 0, 0, 0, 0};
    parallel_rows(n, threads, [&](WS& ws, long k) {
      double* qk = Qout.data + k * rows * nq_;
      double* vk = Vout.data + k * rows * nv_;
      std::memcpy(qk, Q0.data + k * nq_, sizeof(double) * nq_);
      std::memcpy(vk, V0.data + k * nv_, sizeof(double) * nv_);
      Stepper stepper(model_, hm_, ws, none, TAU.data + k * nv_, zero6);
      long step = 0;
      int st = kOK;
      for (; step < n_steps; ++step) {
        std::memcpy(qk + (step + 1) * nq_, qk + step * nq_, sizeof(double) * nq_);
        std::memcpy(vk + (step + 1) * nv_, vk + step * nv_, sizeof(double) * nv_);
        long one = 0;
        st = stepper.run(qk + (step + 1) * nq_, vk + (step + 1) * nv_, step, h, 1, max_speed, one);
        if (st != kOK) break;
      }
      status.data[k] = st;
      done.data[k] = step;
    });
    return kOK;
  }

  // fn(workspace, row) for rows [0, n) on `threads` threads (the caller's one of them).
  template <typename Fn>
  void parallel_rows(long n, int threads, Fn fn) {
    threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<long>(n, 1))));
    auto work = [&](int t) {
      Lease ws(*this);
      for (long k = t * n / threads; k < (t + 1) * n / threads; ++k) fn(*ws, k);
    };
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads - 1));
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }

 private:
  // The motion (times, points) as stepper.hpp reads it: quintic waypoints (a row per
  // time), a piecewise cubic (4 rows per interval) or none; false for other sizes.
  bool read_motion(const In& times, const In& points, JointMotion& m) const {
    const int nd = nv() - 6;
    if (!(times.is({-1}) && points.is({-1, nd}))) return false;
    const std::ptrdiff_t nt = times.dim(0), rows = points.dim(0);
    if (!(rows == nt || (nt >= 2 && rows == 4 * (nt - 1)) || (nt == 0 && rows == 0)))
      return false;
    m.times = times.data;
    m.points = points.data;
    m.n_times = static_cast<int>(nt);
    m.n_rows = static_cast<int>(rows);
    m.nd = nd;
    return true;
  }
  // The joint limits of a run of n_steps steps (free dynamics only): nothing read for
  // kIGNORE; else lower, upper (nd,) and the events (n_steps, nd). false for sizes the
  // core cannot read, a mode it does not know, or limits with a motion.
  bool read_limits(const In& lower, const In& upper, const OutBytes& events, long n_steps,
                   int mode, const JointMotion& motion, JointLimits& limits) const {
    if (mode == kIGNORE) return true;
    const std::ptrdiff_t nd = nv() - 6;
    if (!(lower.is({nd}) && upper.is({nd}) && events.is({n_steps, nd}) && motion.empty() &&
          (mode == kSTOP || mode == kERROR)))
      return false;
    limits.lower = lower.data;
    limits.upper = upper.data;
    limits.events = events.data;
    limits.mode = mode;
    return true;
  }

  std::unique_ptr<WS> acquire() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<WS> ws = std::move(free_.back());
        free_.pop_back();
        return ws;
      }
    }
    return std::make_unique<WS>(model_);
  }
  void release(std::unique_ptr<WS> ws) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(ws));
  }

  Model model_;
  HydroModel<double> hm_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<WS>> free_;
};

}  // namespace uvms
