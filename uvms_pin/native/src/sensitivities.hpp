// Exact forward sensitivities of a replay (joints prescribed, vehicle floating) to P
// model parameters: the compiled port of uvms_pin/sim/sensitivities.py
// (replay_sensitivities_reference, the specification; tests/sim/test_sensitivities.py
// compares the two to round-off).
//
// The nominal run is the stepper's (stepper.hpp, Stepper::run with a motion), step for
// step the same arithmetic, so its states are bit for bit those of simulate. At each
// RKMK4 stage, after the hybrid algorithm gave a_s at (q_s, v_s), the vehicle's
// acceleration moves by
//     da_b = -M_bb^-1 (dtau_b/dq_b dq_b + dtau_b/dv_b dv_b + C_b),
// with
//  * M_bb^-1 the hybrid pass's own D^-1 of the free flyer, the inverse of its
//    articulated inertia (the prescribed joints pass their inertias whole, so it is the
//    composite inertia, the CRBA's vehicle block) plus the root's armature;
//  * dtau_b/dq_b, dtau_b/dv_b (6 x 6) the tangent recursion of derivatives.hpp along
//    the root's 12 directions only, with only the root's rows: the kinematics it needs
//    (twists, accelerations, placements) are those the hybrid pass left, the same as
//    the RNEA's at (q_s, v_s, a_s);
//  * C_b (6 x P) the parameters' forces: for a direction core, the fluid's body wrench
//    of its constants at each joint where they are not zero (fluid_bias plus M_A a,
//    evaluated on the nominal kinematics: the RNEA of a core with zero rigid inertias),
//    carried to the root frame; for a root inertia dI, dI a_1 + nu_1 x* (dI nu_1).
// The stage map's derivatives are those of step_derivatives.hpp on the vehicle's block:
// d(q (+) theta) = Ad(exp6(theta))^-1 dq + Jexp6(theta) d theta (Pinocchio's
// dIntegrate of the free flyer), dk = h (d(Jr^-1 w)/d theta d theta + Jr^-1 dw) by the
// Bernoulli series (StepDerivatives::series). The P directions are carried together
// (forward mode: S_(k+1) = A_k S_k + B_k one column at a time), in matrices allocated
// once per run.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <pinocchio/spatial/explog.hpp>

#include "derivatives.hpp"
#include "step_derivatives.hpp"
#include "stepper.hpp"

namespace uvms {

// The terms of a direction core at one joint whose constants are not all zero: which
// of the laws it has constants for (the others are not evaluated).
struct DirectionJoint {
  int joint = 0;
  bool added_mass = false, strips = false, lines = false, damping = false, vertical = false;
};

// A direction core's constants as the run reads them: its HydroModel, its joints with
// constants, and its parameter's column.
struct DirectionConstants {
  const HydroModel<double>* hm = nullptr;
  std::vector<DirectionJoint> joints;
  int column = 0;
};

// A change dI (6 x 6, root joint frame, linear first) of the root's rigid inertia.
struct RootInertiaChange {
  Eigen::Matrix<double, 6, 6> dI;
  int column = 0;
};

// The joints j >= 1 at which a HydroModel has constants that are not zero, and which.
inline std::vector<DirectionJoint> joints_with_constants(const HydroModel<double>& hm) {
  std::vector<DirectionJoint> out;
  for (int j = 1; j < static_cast<int>(hm.joints.size()); ++j) {
    const JointHydro<double>& jh = hm.joints[j];
    DirectionJoint d;
    d.joint = j;
    d.added_mass = hm.flags.added_mass && jh.has_added_mass;
    d.vertical = (hm.flags.buoyancy && (jh.buoyancy != 0.0 || !jh.buoyancy_moment.isZero(0.0))) ||
                 (hm.flags.gravity && (jh.weight != 0.0 || !jh.weight_moment.isZero(0.0)));
    for (int k = jh.strip_begin; k < jh.strip_end; ++k)
      d.strips = d.strips || (hm.flags.drag && hm.strips.coef[k] != 0.0);
    for (int k = jh.line_begin; k < jh.line_end; ++k)
      d.lines = d.lines || (hm.flags.drag && hm.lines[k].k != 0.0);
    for (const auto& law : jh.damping)
      d.damping = d.damping || (hm.flags.drag && (!law.linear.isZero(0.0) ||
                                                  !law.quadratic.isZero(0.0) ||
                                                  !law.forward.isZero(0.0)));
    if (d.added_mass || d.strips || d.lines || d.damping || d.vertical) out.push_back(d);
  }
  return out;
}

struct ReplaySensitivities {
  using Mat3 = Eigen::Matrix3d;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Mat63 = Eigen::Matrix<double, 6, 3>;
  using Vec3 = Eigen::Vector3d;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using VectorX = Eigen::VectorXd;
  using Cols = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // 6 x P
  using Deriv = Derivatives<double>;
  using Force = pin::ForceTpl<double, 0>;
  using Motion = pin::MotionTpl<double, 0>;

  const Model& model;
  const HydroModel<double>& hm;
  Workspace<double>& ws;
  Stepper st;  // the nominal arithmetic (and its scratch vectors)
  const std::vector<DirectionConstants>& directions;
  const std::vector<RootInertiaChange>& roots;
  const double* c;  // the Bernoulli series' coefficients (StepDerivatives::kCoefficients)
  const int P;
  Cols Sq, Sv, dq_s, dw, da1, da2, da3, da4, dk1, dk2, dk3, dk4, dth, rhs;
  // per joint: the tangents along the root's velocity (d nu, d a: 6 x 6) and rotation
  // (the frame's turn xi: 3 x 3), the subtree's wrench tangents (6 x 6, 6 x 3)
  std::vector<Mat6> d_nu, d_acc, dF_v, to_child, to_parent;
  std::vector<Mat3> xi;
  std::vector<Mat63> dF_r;
  // per joint, for the directions: the relative twist, the current and the up axis in
  // J, the acceleration, the placement in the root's frame
  std::vector<Vec6> nu_r, acc;
  std::vector<Vec3> c_J, z_J;
  std::vector<pin::SE3> root_M;

  ReplaySensitivities(const Model& m, const HydroModel<double>& h, Workspace<double>& w,
                      const JointMotion& motion, const double* thrust,
                      const std::vector<DirectionConstants>& dirs,
                      const std::vector<RootInertiaChange>& rts, const double* coefficients,
                      int n_parameters)
      : model(m), hm(h), ws(w), st(m, h, w, motion, thrust, thrust), directions(dirs),
        roots(rts), c(coefficients), P(n_parameters) {
    for (Cols* x : {&Sq, &Sv, &dq_s, &dw, &da1, &da2, &da3, &da4, &dk1, &dk2, &dk3, &dk4, &dth,
                    &rhs})
      x->setZero(6, P);
    const auto n = static_cast<std::size_t>(m.njoints);
    d_nu.assign(n, Mat6::Zero());
    d_acc = dF_v = to_child = to_parent = d_nu;
    xi.assign(n, Mat3::Zero());
    dF_r.assign(n, Mat63::Zero());
    nu_r.assign(n, Vec6::Zero());
    acc = nu_r;
    c_J.assign(n, Vec3::Zero());
    z_J = c_J;
    root_M.assign(n, pin::SE3::Identity());
    Deriv::scratch(m, w);  // made here, not in the loop
  }

  // The root rows and columns of the RNEA's tangent (derivatives.hpp) at the state the
  // hybrid pass left (the same kinematics as the RNEA's at (q_s, v_s, a_s)), along the
  // root's directions only. Along its velocity: d nu_1 = I, d a_1 = (nu_1 - nu_J,1) x =
  // 0 (the root's twist is its joint's), then d nu_i = X_i d nu_p, d a_i = X_i d a_p -
  // nu_J,i x d nu_i. Along its translation nothing moves (the current and gravity are
  // uniform); along its rotation only the frames turn: xi_1 = I, xi_i = R_i^T xi_p (the
  // world's twist and acceleration, the root's parent's, are zero). Then the wrenches'
  // tangents d f_i = K_i d nu_i + A_i d a_i + G_i xi_i summed into the root:
  // dtau_b = S_1^T d F_1 with S_1 the identity.
  void root_tangent(Mat6& Dq, Mat6& Dv) {
    TangentScratch<double>& ts = Deriv::scratch(model, ws);
    DataT<double>& data = ws.data;
    Deriv::linearize(model, hm, ws, ts, false);
    const WrenchLinearization<double>& lin = ts.lin[kTotal];
    d_nu[1].setIdentity();
    d_acc[1].setZero();
    xi[1].setIdentity();
    for (int i = 2; i < model.njoints; ++i) {
      using Pass = StoreSubspaceStep<double>;
      Pass::run(model.joints[i], data.joints[i], Pass::ArgsType(ts));
      const int p = static_cast<int>(model.parents[i]);
      root_M[i] = root_M[p] * data.liMi[i];  // root_M[1] = I
      to_child[i] = data.liMi[i].toActionMatrixInverse();
      to_parent[i] = data.liMi[i].toDualActionMatrix();
      d_nu[i] = root_M[i].toActionMatrixInverse();  // X_i ... X_2: the root's twist in i
      if (p > 1)
        d_acc[i].noalias() = to_child[i] * d_acc[p];
      else
        d_acc[i].setZero();  // d a_1 = 0
      for (int k = 0; k < 6; ++k)  // - nu_J x d_nu, column by column
        d_acc[i].col(k) -= ts.nu_J[i].cross(Motion(d_nu[i].col(k))).toVector();
      xi[i].noalias() = data.liMi[i].rotation().transpose() * xi[p];
    }
    for (int i = 1; i < model.njoints; ++i) {
      dF_v[i].noalias() = lin.K[i] * d_nu[i];
      if (lin.uses_a[i]) dF_v[i].noalias() += lin.A[i] * d_acc[i];
      dF_r[i].noalias() = lin.G[i] * xi[i];
    }
    for (int i = model.njoints - 1; i >= 2; --i) {  // children (larger indices) first
      const int p = static_cast<int>(model.parents[i]);
      dF_v[p].noalias() += to_parent[i] * dF_v[i];
      dF_r[p].noalias() += to_parent[i] * dF_r[i];
    }
    Dv = dF_v[1];
    Dq.leftCols<3>().setZero();
    Dq.rightCols<3>() = dF_r[1];
  }

  // The applied-sign body wrench of one direction's constants at joint d.joint, plus
  // its M_A a (fluid_bias + M_A a of recursions.hpp, only the laws it has constants
  // for), on the kinematics of this stage's pass.
  Vec6 direction_wrench(const HydroModel<double>& h, const DirectionJoint& d) const {
    const int i = d.joint;
    const JointHydro<double>& jh = h.joints[i];
    Vec6 f = Vec6::Zero();
    if (d.added_mass) {
      f.noalias() = jh.added_mass * acc[i];
      f += added_mass_bias<double>(jh.added_mass, nu_r[i], c_J[i]);
    }
    Vec6 F = Vec6::Zero();  // the applied drag
    if (d.strips) add_strip_drag(h.strips, jh.strip_begin, jh.strip_end, nu_r[i], F);
    if (d.lines) add_line_drag(h.lines, jh.line_begin, jh.line_end, nu_r[i], F);
    if (d.damping)
      for (const auto& law : jh.damping) add_damping_law(law, nu_r[i], F);
    if (d.vertical) {
      if (h.flags.buoyancy) F += vertical_wrench<double>(jh.buoyancy, jh.buoyancy_moment, z_J[i]);
      if (h.flags.gravity) F += vertical_wrench<double>(-jh.weight, -jh.weight_moment, z_J[i]);
    }
    return f - F;
  }

  // C_b (6 x P) added into out: the parameters' forces at the hybrid pass's state
  // (after root_tangent, which placed the joint frames in the root's: root_M).
  void add_parameter_forces(const VectorX& w, const VectorX& a, Cols& out) {
    const DataT<double>& data = ws.data;
    if (!directions.empty()) {
      for (int i = 1; i < model.njoints; ++i) {
        const Eigen::Matrix3d& R = data.oMi[i].rotation();
        nu_r[i] = data.v[i].toVector();
        c_J[i].setZero();
        if (hm.has_current) {
          c_J[i].noalias() = R.transpose() * hm.current_W;
          nu_r[i].head<3>() -= c_J[i];
        }
        z_J[i] = R.row(2).transpose();
        acc[i] = data.a_gf[i].toVector();
      }
      for (const DirectionConstants& d : directions) {
        Vec6 f_root = Vec6::Zero();
        for (const DirectionJoint& j : d.joints) {
          const Vec6 f = direction_wrench(*d.hm, j);
          f_root += j.joint == 1 ? f : root_M[j.joint].act(Force(f)).toVector();
        }
        out.col(d.column) += f_root;
      }
    }
    const Motion nu(w.head<6>());
    for (const RootInertiaChange& r : roots) {
      const Vec6 f = r.dI * w.head<6>();
      out.col(r.column) += r.dI * a.head<6>() + nu.cross(Force(f)).toVector();
    }
  }

  // da (6 x P) of a stage whose hybrid pass just ran at (q_s, w) with acceleration a,
  // the stage's configuration and velocity moving by dq, dw (6 x P).
  int stage(const VectorX& w, const VectorX& a, const Cols& dq, const Cols& dw_, Cols& da) {
    // M_bb^-1: the free flyer's D^-1 of the hybrid pass, (Yaba_1 + armature)^-1 with
    // Yaba_1 the composite inertia (rigid and added) at the root (its joints prescribed)
    using FreeFlyerData = JointCollectionTpl<double, 0>::JointDataFreeFlyer;
    const FreeFlyerData* root = boost::get<FreeFlyerData>(&ws.data.joints[1].toVariant());
    if (root == nullptr) return kBAD_STATE;  // not a free flyer: refused at the core's build
    const Mat6& Minv = root->Dinv;
    Mat6 Dq, Dv;
    root_tangent(Dq, Dv);
    rhs.noalias() = Dq.rightCols<3>().lazyProduct(dq.bottomRows<3>());  // its left half is 0
    rhs.noalias() += Dv.lazyProduct(dw_);
    add_parameter_forces(w, a, rhs);
    da.noalias() = -Minv.lazyProduct(rhs);
    return kOK;
  }

  // out = J0(theta) Sq + J1(theta) d_theta: d(q (+) theta) of the free flyer.
  void configuration(const VectorX& theta, const Cols& d_theta, Cols& out) const {
    const Motion m(theta.head<6>());
    const Mat6 J0 = pin::exp6(m).toDualActionMatrix().transpose();
    Mat6 J1;
    pin::Jexp6<pin::SETTO>(m, J1);
    out.noalias() = J0.lazyProduct(Sq);
    out.noalias() += J1.lazyProduct(d_theta);
  }

  // dk = h (d(Jr^-1 w)/d theta d_theta + Jr^-1 dw_): the stage map's derivative.
  int rate(const VectorX& theta, const Cols& d_theta, const VectorX& w, const Cols& dw_,
           double h, Cols& dk) const {
    const Vec6 th = theta.head<6>(), w6 = w.head<6>();
    if (!(th.tail<3>().norm() < StepDerivatives::kMaxStageRotation)) return kSTAGE_ROTATION;
    Mat6 J, D;
    StepDerivatives::series(th, w6, c, J, D);
    dk.noalias() = D.lazyProduct(d_theta);
    dk.noalias() += J.lazyProduct(dw_);
    dk *= h;
    return kOK;
  }

  // One step from (q, v) at t = k h in place, with the sensitivities (Sq, Sv): the
  // arithmetic of Stepper::run (its nominal lines verbatim), then the same checks.
#define UVMS_TRY(call)                \
  do {                                \
    const int status_ = (call);       \
    if (status_ != kOK) return status_; \
  } while (0)
  int step(double* q, double* v, long k, double h, double max_speed) {
    const int nq = model.nq, nv = model.nv;
    const bool tangents = P > 0;
    Eigen::Map<VectorX> qm(q, nq), vm(v, nv);
    const double t = static_cast<double>(k) * h;
    st.q1 = qm;
    st.v1 = vm;
    UVMS_TRY(st.dynamics(t, st.q1.data(), st.v1.data(), st.a1.data()));
    if (tangents) UVMS_TRY(stage(st.v1, st.a1, Sq, Sv, da1));
    st.k1 = h * st.v1;
    st.half = 0.5 * st.k1;
    st.vs = st.v1 + 0.5 * h * st.a1;
    st.integrate(st.q1, st.half, st.qs);
    UVMS_TRY(st.dynamics(t + 0.5 * h, st.qs.data(), st.vs.data(), st.a2.data()));
    if (tangents) {
      dk1 = h * Sv;
      dth = 0.5 * dk1;
      configuration(st.half, dth, dq_s);
      dw = Sv + 0.5 * h * da1;
      UVMS_TRY(stage(st.vs, st.a2, dq_s, dw, da2));
      UVMS_TRY(rate(st.half, dth, st.vs, dw, h, dk2));
    }
    Stepper::tangent(st.half, st.vs, st.k2);
    st.k2 *= h;
    st.half = 0.5 * st.k2;
    st.vs = st.v1 + 0.5 * h * st.a2;
    st.integrate(st.q1, st.half, st.qs);
    UVMS_TRY(st.dynamics(t + 0.5 * h, st.qs.data(), st.vs.data(), st.a3.data()));
    if (tangents) {
      dth = 0.5 * dk2;
      configuration(st.half, dth, dq_s);
      dw = Sv + 0.5 * h * da2;
      UVMS_TRY(stage(st.vs, st.a3, dq_s, dw, da3));
      UVMS_TRY(rate(st.half, dth, st.vs, dw, h, dk3));
    }
    Stepper::tangent(st.half, st.vs, st.k3);
    st.k3 *= h;
    st.vs = st.v1 + h * st.a3;
    st.integrate(st.q1, st.k3, st.qs);
    UVMS_TRY(st.dynamics(t + h, st.qs.data(), st.vs.data(), st.a4.data()));
    if (tangents) {
      configuration(st.k3, dk3, dq_s);
      dw = Sv + h * da3;
      UVMS_TRY(stage(st.vs, st.a4, dq_s, dw, da4));
      UVMS_TRY(rate(st.k3, dk3, st.vs, dw, h, dk4));
    }
    Stepper::tangent(st.k3, st.vs, st.k4);
    st.k4 *= h;
    for (int j = 0; j < nv; ++j) {
      st.half[j] = (st.k1[j] + 2.0 * st.k2[j] + 2.0 * st.k3[j] + st.k4[j]) / 6.0;
      st.vs[j] = st.v1[j] + h * (st.a1[j] + 2.0 * st.a2[j] + 2.0 * st.a3[j] + st.a4[j]) / 6.0;
    }
    if (tangents) {
      dth = (dk1 + 2.0 * dk2 + 2.0 * dk3 + dk4) / 6.0;
      configuration(st.half, dth, dq_s);  // the next Sq
    }
    st.integrate(st.q1, st.half, st.qs);
    st.constrain(static_cast<double>(k + 1) * h, st.qs.data(), st.vs.data());
    double speed = 0.0;
    for (int j = 0; j < nv; ++j) {
      if (!std::isfinite(st.vs[j])) return kDIVERGED;
      speed = std::max(speed, std::abs(st.vs[j]));
    }
    for (int j = 0; j < nq; ++j)
      if (!std::isfinite(st.qs[j])) return kDIVERGED;
    if (speed > max_speed) return kDIVERGED;
    if (tangents) {
      Sq.swap(dq_s);
      Sv += h * (da1 + 2.0 * da2 + 2.0 * da3 + da4) / 6.0;
      if (!(Sq.allFinite() && Sv.allFinite())) return kNOT_FINITE;
    }
    qm = st.qs;
    vm = st.vs;
    return kOK;
  }
#undef UVMS_TRY
};

}  // namespace uvms
