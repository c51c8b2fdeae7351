// Featherstone's recursions with the fluid inside, on Pinocchio's joint models.
//
// Structure of Pinocchio's aba.hxx / rnea.hxx / crba.hxx (a visitor per pass, the
// local convention for ABA and RNEA, the world convention for CRBA), templated on
// the scalar. The differences from the rigid algorithms:
//  * every inertia is I_i + M_A,J (the rigid spatial inertia of joint i's links and
//    their added mass, a general symmetric 6x6: ABA and CRBA never need the rigid
//    structure);
//  * every bias force carries the fluid: p_i = v_i x* I_i v_i + b_A,i - F_i, with
//    b_A the added-mass velocity terms (laws.hpp, added_mass_bias) and F_i the
//    applied drag, buoyancy and gravity wrenches (laws.hpp), evaluated per joint in
//    the first pass, from the pose and the twist only;
//  * the model's gravity is zero: gravity is one of those wrenches (eq. 40.9, with
//    buoyancy), so a state at rest gives exactly zero bias.
// With the fluid off and gravity on, each recursion is Pinocchio's (checked to
// round-off against pin.aba / pin.rnea / pin.crba in tests/native/test_core.py).
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Cholesky>
#include <pinocchio/algorithm/aba.hpp>  // internal::SE3actOn
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>
#include <pinocchio/multibody/visitor.hpp>

#include "codes.hpp"
#include "joint_collection.hpp"
#include "laws.hpp"

namespace uvms {

namespace pin = pinocchio;

template <typename Scalar>
struct TangentScratch;  // derivatives.hpp

// The per-thread scratch of the recursions: Pinocchio's Data and the fluid's extra.
template <typename Scalar>
struct Workspace {
  using T = Types<Scalar>;
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  Data data;
  std::vector<typename T::Vec6> term[kTermRows];  // per-term wrenches (terms passes only)
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> prescribed;  // hybrid: the given accelerations
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> zeros;       // nv zeros (the bias: RNEA at a = 0)
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Q;  // terms
  bool keep_terms = false;
  std::shared_ptr<TangentScratch<Scalar>> tangent;  // the derivatives' (made on first use)
  explicit Workspace(const Model& model)
      : data(model), prescribed(Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(model.nv)),
        zeros(Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(model.nv)), Q(kTermRows, model.nv) {
    const auto n = static_cast<std::size_t>(model.njoints);
    for (auto& t : term) t.assign(n, T::Vec6::Zero());
  }
};

// I_parent = X* I X*^T for a 6x6 inertia-like matrix I (I + M_A: not a rigid
// Inertia) in a child frame placed at M in the parent: Pinocchio's SE3actOn, which its
// ABA uses for the same articulated inertias (aba.hxx).
template <typename Scalar>
inline typename Types<Scalar>::Mat6 inertia_to_parent(const typename Types<Scalar>::SE3& M,
                                                      const typename Types<Scalar>::Mat6& I) {
  return pin::impl::internal::SE3actOn<Scalar>::run(M, I);
}

// The fluid's part of joint i's bias force, b_A - F (drag, buoyancy, gravity), from
// its pose oMi and twist v_i; the per-term applied wrenches are kept when asked.
template <typename Scalar>
inline typename Types<Scalar>::Vec6 fluid_bias(const HydroModel<Scalar>& hm,
                                               const JointHydro<Scalar>& jh,
                                               const typename Types<Scalar>::SE3& oMi,
                                               const typename Types<Scalar>::Vec6& v_i,
                                               Workspace<Scalar>& ws, std::size_t i) {
  using T = Types<Scalar>;
  const typename T::Mat3& R = oMi.rotation();
  typename T::Vec6 nu_r = v_i;  // the relative twist
  typename T::Vec3 c_J = T::Vec3::Zero();  // the current in J
  if (hm.has_current) {
    c_J.noalias() = R.transpose() * hm.current_W;
    nu_r.template head<3>() -= c_J;
  }
  typename T::Vec6 b = T::Vec6::Zero();
  if (hm.flags.added_mass && jh.has_added_mass) {
    b = added_mass_bias<Scalar>(jh.added_mass, nu_r, c_J);
    if (ws.keep_terms) ws.term[kADDED_MASS][i] = b;  // completed with -M_A a by the caller
  } else if (ws.keep_terms) {
    ws.term[kADDED_MASS][i].setZero();
  }
  if (hm.flags.drag) {
    const typename T::Vec6 F = drag_wrench(hm, jh, nu_r);
    b -= F;
    if (ws.keep_terms) ws.term[kDRAG][i] = F;
  } else if (ws.keep_terms) {
    ws.term[kDRAG][i].setZero();
  }
  if (!ws.keep_terms && (hm.flags.buoyancy || hm.flags.gravity)) {
    // one vertical force for both (parallel forces: their sum at the weighted center)
    const typename T::Vec3 z_J = R.row(2).transpose();  // the world's up axis in J
    const Scalar F = (hm.flags.buoyancy ? jh.buoyancy : Scalar(0)) -
                     (hm.flags.gravity ? jh.weight : Scalar(0));
    typename T::Vec3 moment = T::Vec3::Zero();
    if (hm.flags.buoyancy) moment += jh.buoyancy_moment;
    if (hm.flags.gravity) moment -= jh.weight_moment;
    b -= vertical_wrench<Scalar>(F, moment, z_J);
  } else if (hm.flags.buoyancy || hm.flags.gravity) {
    const typename T::Vec3 z_J = R.row(2).transpose();  // the world's up axis in J
    if (hm.flags.buoyancy) {
      const typename T::Vec6 F = vertical_wrench<Scalar>(jh.buoyancy, jh.buoyancy_moment, z_J);
      b -= F;
      if (ws.keep_terms) ws.term[kBUOYANCY][i] = F;
    }
    if (hm.flags.gravity) {
      const typename T::Vec6 F = vertical_wrench<Scalar>(-jh.weight, -jh.weight_moment, z_J);
      b -= F;
      if (ws.keep_terms) ws.term[kGRAVITY][i] = F;
    }
  }
  if (ws.keep_terms) {
    if (!hm.flags.buoyancy) ws.term[kBUOYANCY][i].setZero();
    if (!hm.flags.gravity) ws.term[kGRAVITY][i].setZero();
  }
  return b;
}

// Forward pass of ABA, RNEA and the hybrid algorithm: joint kinematics, twists, the
// bias accelerations (with S qdd and the parent's acceleration when WithAcceleration:
// RNEA), the inertias I + M_A (ABA) and the bias forces with the fluid.
template <typename Scalar, bool WithAcceleration, typename ConfigVector, typename TangentVector>
struct ForwardStep
    : public pin::fusion::JointUnaryVisitorBase<
          ForwardStep<Scalar, WithAcceleration, ConfigVector, TangentVector>> {
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  typedef boost::fusion::vector<const Model&, Data&, const HydroModel<Scalar>&,
                                Workspace<Scalar>&, const ConfigVector&, const TangentVector&,
                                const TangentVector&>
      ArgsType;

  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   const Model& model, Data& data, const HydroModel<Scalar>& hm,
                   Workspace<Scalar>& ws, const ConfigVector& q, const TangentVector& v,
                   const TangentVector& qdd) {
    using Force = pin::ForceTpl<Scalar, 0>;
    const pin::JointIndex i = jmodel.id();
    const pin::JointIndex parent = model.parents[i];
    jmodel.calc(jdata.derived(), q, v);
    data.liMi[i] = model.jointPlacements[i] * jdata.M();
    if (parent > 0)
      data.oMi[i] = data.oMi[parent] * data.liMi[i];
    else
      data.oMi[i] = data.liMi[i];
    data.v[i] = jdata.v();
    if (parent > 0) data.v[i] += data.liMi[i].actInv(data.v[parent]);
    data.a_gf[i] = jdata.c() + (data.v[i] ^ jdata.v());
    if (WithAcceleration) {
      data.a_gf[i] += jdata.S() * jmodel.jointVelocitySelector(qdd);
      data.a_gf[i] += data.liMi[i].actInv(data.a_gf[parent]);
    }
    const JointHydro<Scalar>& jh = hm.joints[i];
    const auto b = fluid_bias(hm, jh, data.oMi[i], data.v[i].toVector(), ws, i);
    data.h[i] = model.inertias[i] * data.v[i];
    data.f[i] = data.v[i].cross(data.h[i]);
    if (WithAcceleration) {
      data.f[i] += model.inertias[i] * data.a_gf[i];
      if (ws.keep_terms) ws.term[kRIGID][i] = data.f[i].toVector();
      if (hm.flags.added_mass && jh.has_added_mass) {
        if (ws.keep_terms) {
          const typename Types<Scalar>::Vec6 MAa = jh.added_mass * data.a_gf[i].toVector();
          data.f[i].toVector() += MAa;
          ws.term[kADDED_MASS][i] += MAa;
        } else {
          data.f[i].toVector().noalias() += jh.added_mass * data.a_gf[i].toVector();
        }
      }
      if (ws.keep_terms) ws.term[kADDED_MASS][i] = -ws.term[kADDED_MASS][i];
    } else {
      data.Yaba[i] = model.inertias[i].matrix();
      if (hm.flags.added_mass && jh.has_added_mass) data.Yaba[i] += jh.added_mass;
    }
    data.f[i].toVector() += b;
  }
};

// True when the pivot of ABA at this joint, D = S^T Ia S + armature, is
// positive-definite: from D^-1 for one degree of freedom (the 1-dof joints' calc_aba
// sets only Dinv), by Cholesky of D (StU) otherwise (the free flyer sets it).
template <typename JointData>
inline bool positive_definite(const JointData& jdata) {
  if (jdata.Dinv().rows() == 1) return jdata.Dinv()(0, 0) > 0;  // NaN is refused too
  Eigen::LLT<typename std::decay<decltype(jdata.StU())>::type::PlainObject> llt(jdata.StU());
  return llt.info() == Eigen::Success;
}

// ABA backward pass (Pinocchio's local convention, with I + M_A and the fluid's bias).
template <typename Scalar>
struct AbaBackwardStep : public pin::fusion::JointUnaryVisitorBase<AbaBackwardStep<Scalar>> {
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  typedef boost::fusion::vector<const Model&, Data&, bool&> ArgsType;

  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   const Model& model, Data& data, bool& ok) {
    const pin::JointIndex i = jmodel.id();
    const pin::JointIndex parent = model.parents[i];
    typename Data::Inertia::Matrix6& Ia = data.Yaba[i];
    jmodel.jointVelocitySelector(data.u) -= jdata.S().transpose() * data.f[i];
    jmodel.calc_aba(jdata.derived(), jmodel.jointVelocitySelector(model.armature), Ia,
                    parent > 0);
    if (!positive_definite(jdata)) ok = false;
    if (parent > 0) {
      auto& pa = data.f[i];
      pa.toVector().noalias() +=
          Ia * data.a_gf[i].toVector() + jdata.UDinv() * jmodel.jointVelocitySelector(data.u);
      data.Yaba[parent] += inertia_to_parent<Scalar>(data.liMi[i], Ia);
      data.f[parent] += data.liMi[i].act(pa);
    }
  }
};

// ABA second forward pass: the accelerations.
template <typename Scalar>
struct AbaForwardStep2 : public pin::fusion::JointUnaryVisitorBase<AbaForwardStep2<Scalar>> {
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  typedef boost::fusion::vector<const Model&, Data&> ArgsType;

  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   const Model& model, Data& data) {
    const pin::JointIndex i = jmodel.id();
    const pin::JointIndex parent = model.parents[i];
    data.a_gf[i] += data.liMi[i].actInv(data.a_gf[parent]);
    jmodel.jointVelocitySelector(data.ddq).noalias() =
        jdata.Dinv() * jmodel.jointVelocitySelector(data.u) -
        jdata.UDinv().transpose() * data.a_gf[i].toVector();
    data.a_gf[i] += jdata.S() * jmodel.jointVelocitySelector(data.ddq);
  }
};

// RNEA backward pass: tau_i = S_i^T f_i, f_parent += X* f_i; the per-term wrenches
// too when kept (Q_t = S^T of each, accumulated the same way).
template <typename Scalar>
struct RneaBackwardStep : public pin::fusion::JointUnaryVisitorBase<RneaBackwardStep<Scalar>> {
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  using MatQ = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  typedef boost::fusion::vector<const Model&, Data&, Workspace<Scalar>&, MatQ&> ArgsType;

  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   const Model& model, Data& data, Workspace<Scalar>& ws, MatQ& Q) {
    using Force = pin::ForceTpl<Scalar, 0>;
    const pin::JointIndex i = jmodel.id();
    const pin::JointIndex parent = model.parents[i];
    jmodel.jointVelocitySelector(data.tau).noalias() = jdata.S().transpose() * data.f[i];
    if (parent > 0) data.f[parent] += data.liMi[i].act(data.f[i]);
    if (ws.keep_terms) {
      for (int t = 0; t < kTermRows; ++t) {
        const Force F(ws.term[t][i]);
        const Eigen::Matrix<Scalar, JointModel::NV, 1> Qi = jdata.S().transpose() * F;
        Q.row(t).segment(jmodel.idx_v(), jmodel.nv()) = Qi.transpose();
        if (parent > 0) ws.term[t][parent] += data.liMi[i].act(F).toVector();
      }
    }
  }
};

// Hybrid dynamics backward pass: the root (the free vehicle) is a free joint of ABA;
// every other joint has its acceleration prescribed, so its articulated inertia and
// bias pass to the parent whole (Featherstone 2008, sec. 9.2):
//   I^a = I^A_i,  p^a = p^A_i + I^A_i (c_i + S_i qdd_i).
template <typename Scalar, typename TangentVector>
struct HybridBackwardStep
    : public pin::fusion::JointUnaryVisitorBase<HybridBackwardStep<Scalar, TangentVector>> {
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  typedef boost::fusion::vector<const Model&, Data&, const TangentVector&, bool&> ArgsType;

  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   const Model& model, Data& data, const TangentVector& qdd, bool& ok) {
    using Motion = pin::MotionTpl<Scalar, 0>;
    using Force = pin::ForceTpl<Scalar, 0>;
    const pin::JointIndex i = jmodel.id();
    const pin::JointIndex parent = model.parents[i];
    typename Data::Inertia::Matrix6& Ia = data.Yaba[i];
    if (parent == 0) {  // the free root
      jmodel.jointVelocitySelector(data.u) -= jdata.S().transpose() * data.f[i];
      jmodel.calc_aba(jdata.derived(), jmodel.jointVelocitySelector(model.armature), Ia, false);
      if (!positive_definite(jdata)) ok = false;
      return;
    }
    Motion a_i = data.a_gf[i];
    a_i += jdata.S() * jmodel.jointVelocitySelector(qdd);
    const Force pa(data.f[i].toVector() + Ia * a_i.toVector());
    data.Yaba[parent] += inertia_to_parent<Scalar>(data.liMi[i], Ia);
    data.f[parent] += data.liMi[i].act(pa);
  }
};

// Hybrid forward pass: the root's acceleration from ABA, the prescribed joints' given;
// each prescribed joint's force tau_i = S_i^T (I^A_i a_i + p^A_i) + armature qdd_i.
template <typename Scalar, typename TangentVector>
struct HybridForwardStep
    : public pin::fusion::JointUnaryVisitorBase<HybridForwardStep<Scalar, TangentVector>> {
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  typedef boost::fusion::vector<const Model&, Data&, const TangentVector&> ArgsType;

  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   const Model& model, Data& data, const TangentVector& qdd) {
    using Force = pin::ForceTpl<Scalar, 0>;
    const pin::JointIndex i = jmodel.id();
    const pin::JointIndex parent = model.parents[i];
    if (parent == 0) {
      jmodel.jointVelocitySelector(data.ddq).noalias() =
          jdata.Dinv() * jmodel.jointVelocitySelector(data.u) -
          jdata.UDinv().transpose() * data.a_gf[i].toVector();
      data.a_gf[i] += jdata.S() * jmodel.jointVelocitySelector(data.ddq);
      return;
    }
    jmodel.jointVelocitySelector(data.ddq) = jmodel.jointVelocitySelector(qdd);
    data.a_gf[i] += data.liMi[i].actInv(data.a_gf[parent]);
    data.a_gf[i] += jdata.S() * jmodel.jointVelocitySelector(qdd);
    const Force f(data.Yaba[i] * data.a_gf[i].toVector() + data.f[i].toVector());
    jmodel.jointVelocitySelector(data.tau).noalias() = jdata.S().transpose() * f;
    jmodel.jointVelocitySelector(data.tau).array() +=
        jmodel.jointVelocitySelector(model.armature).array() *
        jmodel.jointVelocitySelector(qdd).array();
  }
};

// CRBA, local convention (Featherstone 2008, Table 6.2; Pinocchio's crba.hxx, LOCAL):
// composite inertias I + M_A in each joint's frame, so that a body far from W's origin
// loses no precision (the world-frame inertia of a small link far away is a difference
// of large numbers). The local motion subspaces are kept in data.J.
template <typename Scalar, typename ConfigVector>
struct CrbaForwardStep
    : public pin::fusion::JointUnaryVisitorBase<CrbaForwardStep<Scalar, ConfigVector>> {
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  typedef boost::fusion::vector<const Model&, Data&, const HydroModel<Scalar>&,
                                const ConfigVector&, const bool&, const bool&>
      ArgsType;

  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   const Model& model, Data& data, const HydroModel<Scalar>& hm,
                   const ConfigVector& q, const bool& rigid, const bool& added) {
    const pin::JointIndex i = jmodel.id();
    jmodel.calc(jdata.derived(), q);
    data.liMi[i] = model.jointPlacements[i] * jdata.M();
    jmodel.jointCols(data.J) = jdata.S().matrix();
    auto& Yc = data.Yaba[i];
    if (rigid)
      Yc = model.inertias[i].matrix();
    else
      Yc.setZero();
    const JointHydro<Scalar>& jh = hm.joints[i];
    if (added && hm.flags.added_mass && jh.has_added_mass) Yc += jh.added_mass;
  }
};

template <typename Scalar>
struct CrbaBackwardStep : public pin::fusion::JointUnaryVisitorBase<CrbaBackwardStep<Scalar>> {
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  typedef boost::fusion::vector<const Model&, Data&> ArgsType;

  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   const Model& model, Data& data) {
    using Mat6x = Eigen::Matrix<Scalar, 6, JointModel::NV>;
    const pin::JointIndex i = jmodel.id();
    const int nv_i = jmodel.nv(), idx_i = jmodel.idx_v();
    Mat6x F = data.Yaba[i] * jmodel.jointCols(data.J);  // F = Yc_i S_i
    data.M.block(idx_i, idx_i, nv_i, nv_i).noalias() = jmodel.jointCols(data.J).transpose() * F;
    pin::JointIndex j = i;
    while (model.parents[j] > 0) {  // M_ji = S_j^T (X*_{j <- i} F), up the ancestors
      F = data.liMi[j].toDualActionMatrix() * F;
      j = model.parents[j];
      const int idx_j = model.joints[j].idx_v(), nv_j = model.joints[j].nv();
      data.M.block(idx_j, idx_i, nv_j, nv_i).noalias() =
          data.J.middleCols(idx_j, nv_j).transpose() * F;
    }
    const pin::JointIndex parent = model.parents[i];
    if (parent > 0) data.Yaba[parent] += inertia_to_parent<Scalar>(data.liMi[i], data.Yaba[i]);
  }
};

// ---------------------------------------------------------------- algorithms
template <typename Scalar>
struct Algorithms {
  using T = Types<Scalar>;
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using ConstMap = Eigen::Map<const VectorX>;
  using MatQ = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // True when q is finite and the root quaternion q[3:7] is unit to 1e-12.
  static bool configuration_ok(const Model& model, const Scalar* q) {
    using std::abs;
    using std::isfinite;
    for (int k = 0; k < model.nq; ++k)
      if (!isfinite(q[k])) return false;
    const Scalar n2 = q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6];
    return abs(n2 - Scalar(1)) <= Scalar(1e-12);
  }

  // configuration_ok and v finite.
  static bool state_ok(const Model& model, const Scalar* q, const Scalar* v) {
    using std::isfinite;
    for (int k = 0; k < model.nv; ++k)
      if (!isfinite(v[k])) return false;
    return configuration_ok(model, q);
  }

  static bool finite(const Scalar* x, int n) {
    Scalar total = 0;
    for (int k = 0; k < n; ++k) total += x[k] * Scalar(0);  // NaN for an inf or NaN entry
    return total == total;
  }

  template <bool WithAcceleration>
  static void forward_pass(const Model& model, const HydroModel<Scalar>& hm,
                           Workspace<Scalar>& ws, const ConstMap& q, const ConstMap& v,
                           const ConstMap& qdd) {
    Data& data = ws.data;
    data.v[0].setZero();
    data.a_gf[0].setZero();
    data.f[0].setZero();
    using Pass = ForwardStep<Scalar, WithAcceleration, ConstMap, ConstMap>;
    for (pin::JointIndex i = 1; i < static_cast<pin::JointIndex>(model.njoints); ++i)
      Pass::run(model.joints[i], data.joints[i],
                typename Pass::ArgsType(model, data, hm, ws, q, v, qdd));
  }

  // a = M^-1 (tau - h) by ABA. Returns a Status; a in data.ddq.
  static int forward(const Model& model, const HydroModel<Scalar>& hm, Workspace<Scalar>& ws,
                     const Scalar* q, const Scalar* v, const Scalar* tau, Scalar* a) {
    if (!state_ok(model, q, v)) return kBAD_STATE;
    const int nq = model.nq, nv = model.nv;
    for (int k = 0; k < nv; ++k)
      if (!std::isfinite(tau[k])) return kBAD_STATE;
    Data& data = ws.data;
    ws.keep_terms = false;
    const ConstMap qm(q, nq), vm(v, nv), none(v, nv);
    forward_pass<false>(model, hm, ws, qm, vm, none);
    data.u = Eigen::Map<const VectorX>(tau, nv);
    bool ok = true;
    using Pass2 = AbaBackwardStep<Scalar>;
    for (pin::JointIndex i = model.njoints - 1; i > 0; --i)
      Pass2::run(model.joints[i], data.joints[i], typename Pass2::ArgsType(model, data, ok));
    if (!ok) return finite(data.u.data(), nv) ? kNOT_POSITIVE_DEFINITE : kNOT_FINITE;
    using Pass3 = AbaForwardStep2<Scalar>;
    for (pin::JointIndex i = 1; i < static_cast<pin::JointIndex>(model.njoints); ++i)
      Pass3::run(model.joints[i], data.joints[i], typename Pass3::ArgsType(model, data));
    Eigen::Map<VectorX>(a, nv) = data.ddq;
    return finite(a, nv) ? kOK : kNOT_FINITE;
  }

  // tau = M a + h by RNEA (no mass matrix). With Q (kTermRows x nv, row-major) the
  // per-term generalized forces (rows Term: applied sign for added mass, drag,
  // buoyancy, gravity, then the rigid M_RB a + C_RB v in row kRIGID).
  static int inverse(const Model& model, const HydroModel<Scalar>& hm, Workspace<Scalar>& ws,
                     const Scalar* q, const Scalar* v, const Scalar* qdd, Scalar* tau,
                     Scalar* Q = nullptr) {
    if (!state_ok(model, q, v)) return kBAD_STATE;
    const int nq = model.nq, nv = model.nv;
    for (int k = 0; k < nv; ++k)
      if (!std::isfinite(qdd[k])) return kBAD_STATE;
    Data& data = ws.data;
    ws.keep_terms = Q != nullptr;
    const ConstMap qm(q, nq), vm(v, nv), am(qdd, nv);
    forward_pass<true>(model, hm, ws, qm, vm, am);
    MatQ& Qm = ws.Q;
    using Pass2 = RneaBackwardStep<Scalar>;
    for (pin::JointIndex i = model.njoints - 1; i > 0; --i)
      Pass2::run(model.joints[i], data.joints[i], typename Pass2::ArgsType(model, data, ws, Qm));
    data.tau.array() += model.armature.array() * am.array();
    Eigen::Map<VectorX>(tau, nv) = data.tau;
    if (ws.keep_terms) {
      Qm.row(kRIGID).array() += model.armature.array().transpose() * am.array().transpose();
      Eigen::Map<MatQ>(Q, kTermRows, nv) = Qm;
      if (!finite(Q, kTermRows * nv)) return kNOT_FINITE;
    }
    return finite(tau, nv) ? kOK : kNOT_FINITE;
  }

  // Partial dynamics: vehicle free under `thrust` (6), joint accelerations given
  // (nv - 6); a (nv) and tau (nv: thrust, then the joint forces).
  static int hybrid(const Model& model, const HydroModel<Scalar>& hm, Workspace<Scalar>& ws,
                    const Scalar* q, const Scalar* v, const Scalar* a_joints,
                    const Scalar* thrust, Scalar* a, Scalar* tau) {
    if (!state_ok(model, q, v)) return kBAD_STATE;
    const int nq = model.nq, nv = model.nv;
    Data& data = ws.data;
    VectorX& prescribed = ws.prescribed;  // joint accelerations; the root's entries unused
    prescribed.setZero();
    for (int k = 6; k < nv; ++k) {
      if (!std::isfinite(a_joints[k - 6])) return kBAD_STATE;
      prescribed[k] = a_joints[k - 6];
    }
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(thrust[k])) return kBAD_STATE;
    ws.keep_terms = false;
    const ConstMap qm(q, nq), vm(v, nv), none(v, nv);
    forward_pass<false>(model, hm, ws, qm, vm, none);
    data.u.setZero();
    data.u.template head<6>() = Eigen::Map<const Eigen::Matrix<Scalar, 6, 1>>(thrust);
    bool ok = true;
    using Pass2 = HybridBackwardStep<Scalar, VectorX>;
    for (pin::JointIndex i = model.njoints - 1; i > 0; --i)
      Pass2::run(model.joints[i], data.joints[i],
                 typename Pass2::ArgsType(model, data, prescribed, ok));
    if (!ok) return finite(data.u.data(), nv) ? kNOT_POSITIVE_DEFINITE : kNOT_FINITE;
    using Pass3 = HybridForwardStep<Scalar, VectorX>;
    for (pin::JointIndex i = 1; i < static_cast<pin::JointIndex>(model.njoints); ++i)
      Pass3::run(model.joints[i], data.joints[i], typename Pass3::ArgsType(model, data, prescribed));
    for (int k = 0; k < 6; ++k) tau[k] = thrust[k];
    for (int k = 6; k < nv; ++k) tau[k] = data.tau[k];
    Eigen::Map<VectorX>(a, nv) = data.ddq;
    return finite(a, nv) && finite(tau, nv) ? kOK : kNOT_FINITE;
  }

  // M (full, symmetric, row-major nv x nv) by CRBA: rigid and/or added parts.
  static int mass_matrix(const Model& model, const HydroModel<Scalar>& hm, Workspace<Scalar>& ws,
                         const Scalar* q, Scalar* M, bool rigid = true, bool added = true) {
    if (!configuration_ok(model, q)) return kBAD_STATE;
    const int nq = model.nq, nv = model.nv;
    Data& data = ws.data;
    const ConstMap qm(q, nq);
    using Pass1 = CrbaForwardStep<Scalar, ConstMap>;
    for (pin::JointIndex i = 1; i < static_cast<pin::JointIndex>(model.njoints); ++i)
      Pass1::run(model.joints[i], data.joints[i],
                 typename Pass1::ArgsType(model, data, hm, qm, rigid, added));
    using Pass2 = CrbaBackwardStep<Scalar>;
    for (pin::JointIndex i = model.njoints - 1; i > 0; --i)
      Pass2::run(model.joints[i], data.joints[i], typename Pass2::ArgsType(model, data));
    if (rigid) data.M.diagonal() += model.armature;
    // the blocks above the diagonal (ancestor rows) are set; the rest are zero
    for (int r = 0; r < nv; ++r)
      for (int s = r; s < nv; ++s) {
        const Scalar m = data.M(r, s);
        M[r * nv + s] = m;
        M[s * nv + r] = m;
      }
    return finite(M, nv * nv) ? kOK : kNOT_FINITE;
  }
};

}  // namespace uvms
