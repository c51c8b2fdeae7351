// The recorded samples of a simulation, as arrays: the RKMK4 loop of stepper.hpp that
// keeps the states of the sample instants (and the acceleration its first stage
// evaluates there), and the sample quantities of many states at once.
//
// The specification is the per-sample record of uvms_pin/sim/simulate.py as it was
// (_Run.record) through the single calls of uvms_pin.UVMS:
//  * a: forward_dynamics(q, v, tau) (ABA), or with a prescribed joint motion
//    prescribed_joint_dynamics(q, v, qdd_joints(t), thrust) (the hybrid algorithm);
//  * tau: the applied generalized force; with a motion [thrust; the joint torques that
//    realize it] (here the joint rows of the RNEA at (q, v, a), equal to the hybrid
//    algorithm's to round-off);
//  * the per-term forces: hydro_generalized_forces(q, v, a) (the RNEA with the
//    per-term wrenches, recursions.hpp, rows added mass, drag, buoyancy, gravity);
//  * the kinetic energy 1/2 v^T M(q) v, M with added mass (kinetic_energy), here
//    1/2 sum_i v_i^T (I_i + M_A,i) v_i + 1/2 sum_k armature_k v_k^2 from the twists
//    v_i of the same RNEA pass (the CRBA's M is exactly that quadratic form);
//  * the potential energy sum_i g (m_i z_Gi - rho V_i z_Bi) (potential_energy, eq.
//    40.9), here from the per-joint sums g m, g m c_G, rho g V, rho g V c_B of
//    hydro_model.hpp and the joint placements oMi of the same pass:
//    g m z_G = (g m) p_z + R.row(2) (g m c_G).
// tests/sim/test_recording.py compares every field with the single calls.
#pragma once

#include <cstdint>
#include <cstring>

#include "core.hpp"

namespace uvms {

// One sample at (t, q, v), (q, v) consistent with the motion at t (if any).
// `tau_in` (nv): the applied generalized force (free dynamics) or, with a motion, the
// thrust in its first 6 entries. `a` (nv): read when `known`, else computed.
// Outputs: tau (nv), Q4 (4 x nv, row-major: added mass, drag, buoyancy, gravity, the
// applied sign), kinetic [J], potential [J]. Returns a Status.
inline int record_sample(const Model& model, const HydroModel<double>& hm,
                         Workspace<double>& ws, const JointMotion& motion, double t,
                         const double* q, const double* v, const double* tau_in, bool known,
                         double* a, double* tau, double* Q4, double& kinetic,
                         double& potential) {
  using Alg = Algorithms<double>;
  const int nv = model.nv, nd = nv - 6;
  int status = kOK;
  if (motion.empty()) {
    if (!known) status = Alg::forward(model, hm, ws, q, v, tau_in, a);
    if (status != kOK) return status;
    std::memcpy(tau, tau_in, sizeof(double) * nv);
  } else if (!known) {
    Eigen::VectorXd pos(nd), vel(nd), acc(nd);
    motion.at(t, pos.data(), vel.data(), acc.data());
    status = Alg::hybrid(model, hm, ws, q, v, acc.data(), tau_in, a, tau);
    if (status != kOK) return status;
  }
  Eigen::VectorXd tau_rnea(nv);
  double Q_stack[kTermRows * 64];  // the common case without allocation
  Eigen::VectorXd Q_heap;
  double* Qp = Q_stack;
  if (nv > 64) {
    Q_heap.resize(kTermRows * nv);
    Qp = Q_heap.data();
  }
  status = Alg::inverse(model, hm, ws, q, v, a, tau_rnea.data(), Qp);
  if (status != kOK) return status;
  std::memcpy(Q4, Qp, sizeof(double) * kFluidTerms * nv);
  if (!motion.empty()) {
    for (int k = 0; k < 6; ++k) tau[k] = tau_in[k];
    for (int k = 6; k < nv; ++k) tau[k] = tau_rnea[k];
  }
  // the energies from the RNEA's forward pass: twists v_i, momenta h_i = I_i v_i, oMi
  const DataT<double>& data = ws.data;
  double twice_kinetic = 0.0, pot = 0.0;
  for (pin::JointIndex i = 1; i < static_cast<pin::JointIndex>(model.njoints); ++i) {
    const auto vi = data.v[i].toVector();
    twice_kinetic += vi.dot(data.h[i].toVector());
    const JointHydro<double>& jh = hm.joints[i];
    if (hm.flags.added_mass && jh.has_added_mass) twice_kinetic += vi.dot(jh.added_mass * vi);
    const auto& R = data.oMi[i].rotation();
    const double z = data.oMi[i].translation()[2];
    if (hm.flags.gravity) pot += jh.weight * z + R.row(2).dot(jh.weight_moment);
    if (hm.flags.buoyancy) pot -= jh.buoyancy * z + R.row(2).dot(jh.buoyancy_moment);
  }
  for (int k = 0; k < nv; ++k) twice_kinetic += model.armature[k] * v[k] * v[k];
  kinetic = 0.5 * twice_kinetic;
  potential = pot;
  return std::isfinite(kinetic) && std::isfinite(potential) ? kOK : kNOT_FINITE;
}

// Core::rk4_run's n_steps steps, one at a time, keeping the samples: after the step
// ending at step index k = step0 + s + 1, when k is a multiple of `every` or equals
// `last`, the state is copied to row r of Qs (cap, nq) and Vs (cap, nv); the
// acceleration at that state, which the first stage of the next step evaluates
// (stepper.hpp, Stepper::a1: the same call as forward_dynamics / the hybrid
// algorithm at the same state), to row r of As when that step runs in this call,
// with known[r] = 1 (0: the caller computes it). `recorded` rows are filled.
// Status and (q, v) as Core::rk4_run (`done` steps done).
inline int rk4_record(Core& core, double* q, double* v, long step0, double h, long n_steps,
                      const double* tau, const double* thrust, const JointMotion& motion,
                      double max_speed, const JointLimits& limits, long every, long last,
                      long cap, double* Qs, double* Vs, double* As, std::int8_t* known,
                      long& done, long& recorded) {
  Core::Lease ws(core);
  const Model& model = core.model();
  const int nq = model.nq, nv = model.nv, nd = nv - 6;
  Stepper stepper(model, core.hydro(), *ws, motion, tau, thrust);
  stepper.limits = limits;
  recorded = 0;
  long pending = -1;  // the row whose acceleration the next step's first stage gives
  for (long s = 0; s < n_steps; ++s) {
    done = s;
    if (limits.mode != kIGNORE) stepper.limits.events = limits.events + s * nd;
    long one = 0;
    const int status = stepper.run(q, v, step0 + s, h, 1, max_speed, one);
    if (status != kOK) return status;
    if (pending >= 0) {
      std::memcpy(As + pending * nv, stepper.a1.data(), sizeof(double) * nv);
      known[pending] = 1;
      pending = -1;
    }
    const long k = step0 + s + 1;
    if (k % every == 0 || k == last) {
      if (recorded >= cap) return kBAD_ARRAY;
      std::memcpy(Qs + recorded * nq, q, sizeof(double) * nq);
      std::memcpy(Vs + recorded * nv, v, sizeof(double) * nv);
      known[recorded] = 0;
      pending = recorded++;
    }
  }
  done = n_steps;
  return kOK;
}

inline Core::Recording Core::rk4_record(Out q, Out v, long step0, double h, long n_steps, In tau,
                                        In thrust, In times, In points, double max_speed,
                                        In lower, In upper, OutBytes events, int limit_mode,
                                        long every, long last, Out Qs, Out Vs, Out As,
                                        OutBytes known) {
  const std::ptrdiff_t cap = Qs.dim(0);
  JointMotion motion;
  JointLimits limits;
  UVMS_CHECK_ARGUMENT_SIZES(
      every >= 1 && n_steps >= 0 && q.is({nq()}) && v.is({nv()}) && tau.is({nv()}) &&
      thrust.is({6}) && Qs.is({-1, nq()}) && Vs.is({cap, nv()}) && As.is({cap, nv()}) &&
      known.is({cap}) && read_motion(times, points, motion) &&
      read_limits(lower, upper, events, n_steps, limit_mode, motion, limits));
  long done = 0, recorded = 0;
  const int status = uvms::rk4_record(*this, q.data, v.data, step0, h, n_steps, tau.data,
                                      thrust.data, motion, max_speed, limits, every, last, cap,
                                      Qs.data, Vs.data, As.data, known.data, done, recorded);
  return {status, done, recorded};
}

// TAU (N or 1, nv): the applied force (one row: the same for every state), or with a
// motion the thrust in its first 6 columns.
inline int Core::record_batch(In T, In Q, In V, Out A, InBytes known, In TAU, In times,
                              In points, Out TAU_out, Out F, Out KE, Out PE, OutInts status,
                              int threads) {
  const std::ptrdiff_t n = T.dim(0), nq_ = nq(), nv_ = nv();
  JointMotion motion;
  UVMS_CHECK_ARGUMENT_SIZES(
      T.is({-1}) && Q.is({n, nq_}) && V.is({n, nv_}) && A.is({n, nv_}) && known.is({n}) &&
      TAU.is({-1, nv_}) && (TAU.dim(0) == n || TAU.dim(0) == 1) && TAU_out.is({n, nv_}) &&
      F.is({n, kFluidTerms, nv_}) && KE.is({n}) && PE.is({n}) && status.is({n}) &&
      read_motion(times, points, motion));
  const std::ptrdiff_t tau_stride = TAU.dim(0) == 1 ? 0 : nv_;
  parallel_rows(n, threads, [&](WS& ws, long k) {
    status.data[k] = record_sample(model_, hm_, ws, motion, T.data[k], Q.data + k * nq_,
                                   V.data + k * nv_, TAU.data + k * tau_stride,
                                   known.data[k] != 0, A.data + k * nv_, TAU_out.data + k * nv_,
                                   F.data + k * kFluidTerms * nv_, KE.data[k], PE.data[k]);
  });
  return kOK;
}

}  // namespace uvms
