// Exact derivatives of the inverse and forward dynamics with the fluid inside.
//
// The RNEA of recursions.hpp is differentiated by its tangent recursion (forward-mode
// differentiation written out; the directions of one joint at a time, as the columns
// of 6 x N blocks): Pinocchio's
// convention, the configuration moves along q (+) dq (for the free flyer the SE(3)
// exponential of the body twist dq), v and a are held fixed. A direction dq_k of
// joint j turns j's joint frame by sigma = S_j e_k (its placement becomes
// liMi exp(sigma), the motion subspace S is constant in the child frame for every
// supported joint), so that, in each joint frame i of j's subtree,
//   parent-to-child motion X_i m     ->  X_i dm + (X_i m) x sigma   (i = j)
//   twist        d nu_i = X_i d nu_p (+ (X_i nu_p) x sigma at j)
//   acceleration d a_i  = X_i d a_p (+ (X_i a_p) x sigma at j) + d nu_i x nu_J,i
//   frame turn   xi_i   = X_i xi_p (= sigma at j): R_WJ -> R_WJ exp([xi]_x), so the
//                current and the up axis in J turn by dc = c x xi, dz = z x xi
//   body wrench  d f_i  = (I + M_A) d a_i + K_i d nu_i + G_i xi_i,
// with K_i = d f_i / d nu_i (gyroscopic, added-mass velocity terms, drag) and G_i the
// dependence through the frame's orientation (current, buoyancy, gravity) from
// laws.hpp; and backwards
//   d F_i = d f_i + sum over children c of X*_c (d F_c (+ sigma x* F_c at j)),
//   d tau_i = S_i^T d F_i.
// A direction dv_k gives d nu_j = s = S_j e_k, d a_j = s x nu_J + nu_j x s and no turn.
// dtau/da is M (CRBA). Forward dynamics from the identity RNEA(q, v, ABA(q, v, tau)) =
// tau: da/dx = -M^-1 dtau/dx, da/dtau = M^-1 (Carpentier and Mansard 2018, as
// Pinocchio's computeABADerivatives). Cost O(n nv) for the tangents after one RNEA.
#pragma once

#include <algorithm>
#include <memory>
#include <vector>

#include <Eigen/Cholesky>

#include "laws.hpp"
#include "recursions.hpp"

namespace uvms {

// The linearization after the fluid terms in TangentScratch::lin: the whole body wrench.
inline constexpr int kTotal = kFluidTerms;

// The per-joint linearization of one wrench (a term of the fluid, or the total):
// d f = A d a + K d nu + G xi.
template <typename Scalar>
struct WrenchLinearization {
  using T = Types<Scalar>;
  std::vector<typename T::Mat6> A, K;
  std::vector<typename Types<Scalar>::Mat63> G;
  std::vector<bool> uses_a;  // A is not zero (skip the product otherwise)
  void resize(std::size_t n) {
    A.assign(n, T::Mat6::Zero());
    K.assign(n, T::Mat6::Zero());
    G.assign(n, Types<Scalar>::Mat63::Zero());
    uses_a.assign(n, false);
  }
};

// Scratch of the tangent recursions (one per Workspace, made on first use). The
// tangents of one joint's directions are carried together, as the columns of 6 x N
// blocks (N = 2 nv_j <= 12: its q directions, then its v directions).
template <typename Scalar>
struct TangentScratch {
  using T = Types<Scalar>;
  using Motion = pin::MotionTpl<Scalar, 0>;
  using Block = Eigen::Matrix<Scalar, 6, Eigen::Dynamic, Eigen::ColMajor, 6, 12>;
  using Block3 = Eigen::Matrix<Scalar, 3, Eigen::Dynamic, Eigen::ColMajor, 3, 6>;
  WrenchLinearization<Scalar> lin[5];  // the four terms (kADDED_MASS..kGRAVITY), the total
  std::vector<Motion> nu_J, nu_parent, a_parent;  // S v_i, X_i nu_p, X_i a_p
  std::vector<typename T::Mat6> to_child, to_parent, cross_nu_J;  // X_i, X*_i, [nu_J x]
  std::vector<Block> dnu, da, dF;
  std::vector<Block3> xi;      // the turn's angular part (q directions only)
  std::vector<int> last;       // the last joint of each joint's subtree (Model::subtrees)
  Eigen::Matrix<Scalar, 6, Eigen::Dynamic> S;  // local motion subspaces (6 x nv)
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> M;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> tau, Q;  // the RNEA's outputs (not read)
  Eigen::LLT<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>> llt;

  explicit TangentScratch(const ModelT<Scalar>& model) {
    const auto n = static_cast<std::size_t>(model.njoints);
    for (auto& l : lin) l.resize(n);
    nu_J.assign(n, Motion::Zero());
    nu_parent = a_parent = nu_J;
    to_child.assign(n, T::Mat6::Zero());
    to_parent = cross_nu_J = to_child;
    dnu.assign(n, Block());
    da = dF = dnu;
    xi.assign(n, Block3());
    last.assign(n, 0);
    for (std::size_t i = 1; i < n; ++i)  // a subtree is its root, then its joints in order
      last[i] = static_cast<int>(model.subtrees[i].back());
    S.setZero(6, model.nv);
    M.setZero(model.nv, model.nv);
    tau.setZero(model.nv);
    Q.setZero(kTermRows * model.nv);
  }
};

// After the RNEA's forward pass: the local motion subspace and the joint twist S v.
template <typename Scalar>
struct StoreSubspaceStep
    : public pin::fusion::JointUnaryVisitorBase<StoreSubspaceStep<Scalar>> {
  typedef boost::fusion::vector<TangentScratch<Scalar>&> ArgsType;
  template <typename JointModel>
  static void algo(const pin::JointModelBase<JointModel>& jmodel,
                   pin::JointDataBase<typename JointModel::JointDataDerived>& jdata,
                   TangentScratch<Scalar>& ts) {
    jmodel.jointCols(ts.S) = jdata.S().matrix();
    ts.nu_J[jmodel.id()] = jdata.v();
  }
};

template <typename Scalar>
struct Derivatives {
  using T = Types<Scalar>;
  using Alg = Algorithms<Scalar>;
  using Model = ModelT<Scalar>;
  using Data = DataT<Scalar>;
  using Motion = pin::MotionTpl<Scalar, 0>;
  using Force = pin::ForceTpl<Scalar, 0>;
  using Mat63 = typename Types<Scalar>::Mat63;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using ConstMap = Eigen::Map<const VectorX>;
  using RowMajorMap = Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic,
                                               Eigen::RowMajor>>;

  static TangentScratch<Scalar>& scratch(const Model& model, Workspace<Scalar>& ws) {
    if (!ws.tangent) ws.tangent = std::make_shared<TangentScratch<Scalar>>(model);
    return *ws.tangent;
  }

  // The linearizations of every joint's wrench at the state of the last RNEA pass.
  static void linearize(const Model& model, const HydroModel<Scalar>& hm, Workspace<Scalar>& ws,
                        TangentScratch<Scalar>& ts, bool terms) {
    const Data& data = ws.data;
    for (int i = 1; i < model.njoints; ++i) {
      const JointHydro<Scalar>& jh = hm.joints[i];
      const typename T::Mat3& R = data.oMi[i].rotation();
      const typename T::Vec6 nu = data.v[i].toVector();
      typename T::Vec6 nu_r = nu;
      typename T::Vec3 c_J = T::Vec3::Zero();
      if (hm.has_current) {
        c_J.noalias() = R.transpose() * hm.current_W;
        nu_r.template head<3>() -= c_J;
      }
      const typename T::Mat3 C = pinocchio::skew(c_J);  // dc = [c]_x xi
      const typename T::Vec3 z_J = R.row(2).transpose();
      const typename T::Mat6 I = model.inertias[i].matrix();
      WrenchLinearization<Scalar>& total = ts.lin[kTotal];
      total.A[i] = I;
      total.uses_a[i] = true;
      total.K[i] = gyroscopic_jacobian<Scalar>(I, nu);
      total.G[i].setZero();
      for (int t = 0; t < kFluidTerms && terms; ++t) {
        ts.lin[t].A[i].setZero();
        ts.lin[t].K[i].setZero();
        ts.lin[t].G[i].setZero();
        ts.lin[t].uses_a[i] = false;
      }
      if (hm.flags.added_mass && jh.has_added_mass) {
        typename T::Mat6 Jb;
        Mat63 Jc;
        added_mass_bias_jacobians<Scalar>(jh.added_mass, nu_r, c_J, Jb, Jc);
        // f gains M_A a + b_A(nu - [c; 0], c): d nu_r = d nu - [C xi; 0]
        const Mat63 G = Jc * C - Jb.template leftCols<3>() * C;
        total.A[i] += jh.added_mass;
        total.K[i] += Jb;
        total.G[i] += G;
        if (terms) {  // the applied term is -(M_A a + b_A)
          ts.lin[kADDED_MASS].A[i] = -jh.added_mass;
          ts.lin[kADDED_MASS].uses_a[i] = true;
          ts.lin[kADDED_MASS].K[i] = -Jb;
          ts.lin[kADDED_MASS].G[i] = -G;
        }
      }
      if (hm.flags.drag) {
        const typename T::Mat6 Jd = drag_jacobian(hm, jh, nu_r);
        const Mat63 G = -(Jd.template leftCols<3>() * C);
        total.K[i] -= Jd;  // f gains -F_drag(nu_r)
        total.G[i] -= G;
        if (terms) {
          ts.lin[kDRAG].K[i] = Jd;
          ts.lin[kDRAG].G[i] = G;
        }
      }
      if (hm.flags.buoyancy) {
        const Mat63 G = vertical_wrench_jacobian<Scalar>(jh.buoyancy, jh.buoyancy_moment, z_J);
        total.G[i] -= G;
        if (terms) ts.lin[kBUOYANCY].G[i] = G;
      }
      if (hm.flags.gravity) {
        const Mat63 G = vertical_wrench_jacobian<Scalar>(-jh.weight, -jh.weight_moment, z_J);
        total.G[i] -= G;
        if (terms) ts.lin[kGRAVITY].G[i] = G;
      }
    }
  }

  // The tangents of every joint's twist, acceleration and turn along the directions
  // of joint j (its q directions, then its v directions); nonzero only in j's subtree.
  static void tangent_forward(const Model& model, const Data& data, TangentScratch<Scalar>& ts,
                              int j) {
    const int nj = model.joints[j].nv(), idx = model.joints[j].idx_v();
    const auto Sj = ts.S.middleCols(idx, nj);
    auto& dnu = ts.dnu[j];
    auto& da = ts.da[j];
    dnu.resize(6, 2 * nj);
    da.resize(6, 2 * nj);
    // q: d nu = (X nu_p) x sigma, d a = (X a_p) x sigma + d nu x nu_J, xi = sigma
    dnu.leftCols(nj).noalias() = motion_cross_matrix<Scalar>(ts.nu_parent[j].toVector()) * Sj;
    da.leftCols(nj).noalias() = motion_cross_matrix<Scalar>(ts.a_parent[j].toVector()) * Sj;
    da.leftCols(nj).noalias() -= ts.cross_nu_J[j] * dnu.leftCols(nj);
    // v: d nu = s, d a = s x nu_J + nu x s
    dnu.rightCols(nj) = Sj;
    da.rightCols(nj).noalias() =
        (motion_cross_matrix<Scalar>(data.v[j].toVector()) - ts.cross_nu_J[j]) * Sj;
    ts.xi[j] = Sj.template bottomRows<3>();
    for (int i = j + 1; i <= ts.last[j]; ++i) {
      const int p = static_cast<int>(model.parents[i]);
      ts.dnu[i].noalias() = ts.to_child[i] * ts.dnu[p];
      ts.da[i].noalias() = ts.to_child[i] * ts.da[p];
      ts.da[i].noalias() -= ts.cross_nu_J[i] * ts.dnu[i];
      ts.xi[i].noalias() = data.liMi[i].rotation().transpose() * ts.xi[p];
    }
  }

  // d tau of one wrench (lin, with subtree totals F) along joint j's directions into
  // its columns of out_q and out_v (row-major nv x nv), from tangent_forward's
  // tangents. Rows outside j's subtree and ancestors are not written (they are zero).
  template <typename Totals>
  static void tangent_backward(const Model& model, TangentScratch<Scalar>& ts,
                               const WrenchLinearization<Scalar>& lin, const Totals& F, int j,
                               Scalar* out_q, Scalar* out_v) {
    const int nv = model.nv;
    const int nj = model.joints[j].nv(), idx = model.joints[j].idx_v();
    auto project = [&](int i) {  // d tau_i = S_i^T d F_i
      const auto& joint = model.joints[i];
      const auto& dF = ts.dF[i];
      for (int r = 0; r < joint.nv(); ++r) {
        const int row = joint.idx_v() + r;
        const auto Sr = ts.S.col(row);
        for (int c = 0; c < nj; ++c) {
          out_q[row * nv + idx + c] = Sr.dot(dF.col(c));
          out_v[row * nv + idx + c] = Sr.dot(dF.col(nj + c));
        }
      }
    };
    for (int a = static_cast<int>(model.parents[j]); a > 0; a = static_cast<int>(model.parents[a]))
      ts.dF[a].setZero(6, 2 * nj);
    for (int i = ts.last[j]; i >= j; --i) ts.dF[i].setZero(6, 2 * nj);
    for (int i = ts.last[j]; i >= j; --i) {  // children (larger indices) came first
      auto& dF = ts.dF[i];
      dF.noalias() += lin.K[i] * ts.dnu[i];
      if (lin.uses_a[i]) dF.noalias() += lin.A[i] * ts.da[i];
      dF.leftCols(nj).noalias() += lin.G[i] * ts.xi[i];
      project(i);
      const int p = static_cast<int>(model.parents[i]);
      if (p == 0) continue;
      if (i == j)  // j's placement turns by sigma: X*_j (dF_j + sigma x* F_j) to the parent
        dF.leftCols(nj).noalias() +=
            force_cross_matrix_of_motion<Scalar>(Force(F[i]).toVector()) *
            ts.S.middleCols(idx, nj);
      ts.dF[p].noalias() += ts.to_parent[i] * dF;
    }
    for (int a = static_cast<int>(model.parents[j]); a > 0;) {  // up j's ancestors
      project(a);
      const int p = static_cast<int>(model.parents[a]);
      if (p > 0) ts.dF[p].noalias() += ts.to_parent[a] * ts.dF[a];
      a = p;
    }
  }

  // The RNEA at (q, v, qdd) with its per-joint state for the tangents.
  static int rnea_with_state(const Model& model, const HydroModel<Scalar>& hm,
                             Workspace<Scalar>& ws, TangentScratch<Scalar>& ts, const Scalar* q,
                             const Scalar* v, const Scalar* qdd, bool terms) {
    // the RNEA itself (its checks, both passes; the per-term totals when asked): the
    // forward pass leaves the per-joint kinematics the tangents need, the backward pass
    // the subtree totals of the wrenches (data.f, ws.term)
    const int status = Alg::inverse(model, hm, ws, q, v, qdd, ts.tau.data(),
                                    terms ? ts.Q.data() : nullptr);
    if (status != kOK) return status;
    Data& data = ws.data;
    for (int i = 1; i < model.njoints; ++i) {
      using Pass = StoreSubspaceStep<Scalar>;
      Pass::run(model.joints[i], data.joints[i], typename Pass::ArgsType(ts));
      const int p = static_cast<int>(model.parents[i]);
      ts.nu_parent[i] = data.v[i] - ts.nu_J[i];
      ts.a_parent[i] = p > 0 ? Motion(data.liMi[i].actInv(data.a_gf[p])) : Motion::Zero();
      ts.to_child[i] = data.liMi[i].toActionMatrixInverse();
      ts.to_parent[i] = data.liMi[i].toDualActionMatrix();
      ts.cross_nu_J[i] = motion_cross_matrix<Scalar>(ts.nu_J[i].toVector());
    }
    linearize(model, hm, ws, ts, terms);
    return kOK;
  }

  static bool finite(const Scalar* x, int n) { return Alg::finite(x, n); }

  // dtau/dq and dtau/dv (row-major nv x nv) of the inverse dynamics at (q, v, qdd).
  static int inverse(const Model& model, const HydroModel<Scalar>& hm, Workspace<Scalar>& ws,
                     const Scalar* q, const Scalar* v, const Scalar* qdd, Scalar* dtau_dq,
                     Scalar* dtau_dv) {
    TangentScratch<Scalar>& ts = scratch(model, ws);
    const int status = rnea_with_state(model, hm, ws, ts, q, v, qdd, false);
    if (status != kOK) return status;
    const int nv = model.nv;
    std::fill(dtau_dq, dtau_dq + nv * nv, Scalar(0));
    std::fill(dtau_dv, dtau_dv + nv * nv, Scalar(0));
    for (int j = 1; j < model.njoints; ++j) {
      tangent_forward(model, ws.data, ts, j);
      tangent_backward(model, ts, ts.lin[kTotal], ws.data.f, j, dtau_dq, dtau_dv);
    }
    return finite(dtau_dq, nv * nv) && finite(dtau_dv, nv * nv) ? kOK : kNOT_FINITE;
  }

  // The per-term derivatives: dQ_dq and dQ_dv (4 x nv x nv, row-major blocks) of the
  // applied generalized forces added mass, drag, buoyancy, gravity at (q, v, qdd).
  static int terms(const Model& model, const HydroModel<Scalar>& hm, Workspace<Scalar>& ws,
                   const Scalar* q, const Scalar* v, const Scalar* qdd, Scalar* dQ_dq,
                   Scalar* dQ_dv) {
    TangentScratch<Scalar>& ts = scratch(model, ws);
    const int status = rnea_with_state(model, hm, ws, ts, q, v, qdd, true);
    if (status != kOK) return status;
    const int nv = model.nv;
    std::fill(dQ_dq, dQ_dq + kFluidTerms * nv * nv, Scalar(0));
    std::fill(dQ_dv, dQ_dv + kFluidTerms * nv * nv, Scalar(0));
    for (int j = 1; j < model.njoints; ++j) {
      tangent_forward(model, ws.data, ts, j);
      for (int t = 0; t < kFluidTerms; ++t)
        tangent_backward(model, ts, ts.lin[t], ws.term[t], j, dQ_dq + t * nv * nv,
                         dQ_dv + t * nv * nv);
    }
    return finite(dQ_dq, kFluidTerms * nv * nv) && finite(dQ_dv, kFluidTerms * nv * nv) ? kOK
                                                                                 : kNOT_FINITE;
  }

  // da/dq, da/dv, da/dtau = M^-1 (row-major nv x nv) at (q, v, tau); a into `a`.
  static int forward(const Model& model, const HydroModel<Scalar>& hm, Workspace<Scalar>& ws,
                     const Scalar* q, const Scalar* v, const Scalar* tau, Scalar* a,
                     Scalar* da_dq, Scalar* da_dv, Scalar* Minv) {
    int status = Alg::forward(model, hm, ws, q, v, tau, a);
    if (status != kOK) return status;
    status = inverse(model, hm, ws, q, v, a, da_dq, da_dv);
    if (status != kOK) return status;
    TangentScratch<Scalar>& ts = scratch(model, ws);
    const int nv = model.nv;
    status = Alg::mass_matrix(model, hm, ws, q, ts.M.data(), true, true);  // symmetric
    if (status != kOK) return status;
    ts.llt.compute(ts.M);
    if (ts.llt.info() != Eigen::Success) return kNOT_POSITIVE_DEFINITE;
    RowMajorMap Dq(da_dq, nv, nv), Dv(da_dv, nv, nv), Mi(Minv, nv, nv);
    Mi.setIdentity();
    ts.llt.solveInPlace(Mi);
    Dq = -(Mi * Dq).eval();
    Dv = -(Mi * Dv).eval();
    return finite(da_dq, nv * nv) && finite(da_dv, nv * nv) && finite(Minv, nv * nv)
               ? kOK
               : kNOT_FINITE;
  }
};

}  // namespace uvms
