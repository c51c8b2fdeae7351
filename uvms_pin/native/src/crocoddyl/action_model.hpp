// Crocoddyl's differential action model of a UVMS, compiled: a subclass of Crocoddyl's
// C++ DifferentialActionModelAbstract (as its DifferentialActionModelFreeFwdDynamics,
// crocoddyl/multibody/actions/free-fwddyn.hxx), whose dynamics are the project's core
// (core.hpp) with the fluid inside the recursions:
//
//   tau = actuation(x, u) + d                       (d: a constant generalized disturbance)
//   xout = a = M(q)^-1 (tau - h(q, v))              Core::forward (ABA with added mass,
//                                                   drag, buoyancy, gravity, current)
//   Fx = [da/dq, da/dv] + M^-1 dtau/dx,  Fu = M^-1 dtau/du
//                                                   Core::forward_derivatives (exact,
//                                                   da/dq in the tangent of q, as
//                                                   pinocchio::computeABADerivatives)
//
// The costs (any crocoddyl::CostModelSum on the StateMultibody of the UVMS's Pinocchio
// model, with any of Crocoddyl's residuals) read the data's pinocchio::Data: calc runs
// pinocchio::forwardKinematics(q, v, a) and calcDiff
// pinocchio::computeForwardKinematicsDerivatives(q, v, a) on it, so that frame placement,
// velocity and acceleration residuals and their Jacobians find what FreeFwdDynamics' ABA
// would have left there.
//
// Thread safety: calc and calcDiff on distinct data may run in several threads at once
// (the core leases a workspace per call; each data owns its pinocchio::Data and buffers).
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <crocoddyl/core/actuation-base.hpp>
#include <crocoddyl/core/costs/cost-sum.hpp>
#include <crocoddyl/core/diff-action-base.hpp>
#include <crocoddyl/multibody/data/multibody.hpp>
#include <crocoddyl/multibody/states/multibody.hpp>
#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics-derivatives.hpp>
#include <pinocchio/algorithm/kinematics.hpp>

#include "../core.hpp"

namespace uvms_croc {

using Scalar = double;
using VectorXs = Eigen::VectorXd;
using MatrixXs = Eigen::MatrixXd;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using StateMultibody = crocoddyl::StateMultibodyTpl<double>;
using ActuationModelAbstract = crocoddyl::ActuationModelAbstractTpl<double>;
using CostModelSum = crocoddyl::CostModelSumTpl<double>;
using DAMAbstract = crocoddyl::DifferentialActionModelAbstractTpl<double>;
using DADAbstract = crocoddyl::DifferentialActionDataAbstractTpl<double>;

// A core status other than OK as an exception, for the Python entries only (module.cpp):
// the models' own methods keep it in the data (Crocoddyl runs them inside OpenMP loops).
inline void check_status(int status, const char* what) {
  if (status == uvms::kOK) return;
  static const char* names[] = {"OK", "BAD_STATE", "NOT_POSITIVE_DEFINITE", "DIVERGED",
                                "NOT_FINITE", "BAD_ARRAY", "JOINT_LIMIT", "STAGE_ROTATION"};
  const char* name = status >= 0 && status < 8 ? names[status] : "unknown";
  throw std::runtime_error(std::string(what) + ": the compiled core returned " + name +
                           (status == uvms::kBAD_STATE
                                ? " (x or the actuation's tau not finite, or the quaternion "
                                  "not unit to 1e-6)"
                                : ""));
}

template <typename T>
uvms::ArrayView<T> as_view(T* data, std::ptrdiff_t rows, std::ptrdiff_t cols = -1) {
  uvms::ArrayView<T> v;
  v.data = data;
  v.ndim = cols < 0 ? 1 : 2;
  v.shape = {{rows, cols < 0 ? 0 : cols, 0}};
  return v;
}

struct DifferentialActionDataUVMS;

class DifferentialActionModelUVMS : public DAMAbstract {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  using Base = DAMAbstract;
  using Data = DifferentialActionDataUVMS;

  DifferentialActionModelUVMS(std::shared_ptr<uvms::Core> core,
                              std::shared_ptr<StateMultibody> state,
                              std::shared_ptr<ActuationModelAbstract> actuation,
                              std::shared_ptr<CostModelSum> costs)
      : Base(state, actuation->get_nu(), costs->get_nr()),
        core_(std::move(core)),
        actuation_(std::move(actuation)),
        costs_(std::move(costs)),
        pinocchio_(state->get_pinocchio().get()),
        disturbance_(VectorXs::Zero(state->get_nv())) {
    if (core_->nq() != static_cast<int>(state->get_nq()) ||
        core_->nv() != static_cast<int>(state->get_nv()))
      throw std::invalid_argument("the state's Pinocchio model is not the core's (nq, nv)");
    if (costs_->get_nu() != nu_)
      throw std::invalid_argument("costs have nu = " + std::to_string(costs_->get_nu()) +
                                  ", the actuation nu = " + std::to_string(nu_));
    const auto& a = *actuation_->get_state();
    if (a.get_nx() != state_->get_nx() || a.get_ndx() != state_->get_ndx() ||
        a.get_nv() != state_->get_nv())
      throw std::invalid_argument("the actuation's state (nx = " + std::to_string(a.get_nx()) +
                                  ") is not the costs' state (nx = " +
                                  std::to_string(state_->get_nx()) + ")");
    Base::u_lb_ = actuation_->get_u_lb();
    Base::u_ub_ = actuation_->get_u_ub();
  }
  virtual ~DifferentialActionModelUVMS() = default;

  void calc(const std::shared_ptr<DADAbstract>& data, const Eigen::Ref<const VectorXs>& x,
            const Eigen::Ref<const VectorXs>& u) override;
  void calc(const std::shared_ptr<DADAbstract>& data,
            const Eigen::Ref<const VectorXs>& x) override;
  void calcDiff(const std::shared_ptr<DADAbstract>& data, const Eigen::Ref<const VectorXs>& x,
                const Eigen::Ref<const VectorXs>& u) override;
  void calcDiff(const std::shared_ptr<DADAbstract>& data,
                const Eigen::Ref<const VectorXs>& x) override;
  std::shared_ptr<DADAbstract> createData() override;
  // The control that holds the state still (a = 0), exactly: tau = h(q, v) - d (the
  // core's RNEA at zero acceleration), u = the actuation's commands(tau) (u = tau for
  // ActuationModelFull, the least-norm forces and joint torques for the thrusters).
  void quasiStatic(const std::shared_ptr<DADAbstract>& data, Eigen::Ref<VectorXs> u,
                   const Eigen::Ref<const VectorXs>& x, const std::size_t maxiter = 100,
                   const Scalar tol = Scalar(1e-9)) override;
  bool checkData(const std::shared_ptr<DADAbstract>& data) override;
  // The checked data of a call (sizes, ownership) with its q set (module.cpp too).
  DifferentialActionDataUVMS* data_of(const std::shared_ptr<DADAbstract>& data,
                                      const Eigen::Ref<const VectorXs>& x,
                                      const Eigen::Ref<const VectorXs>* u) const;

  std::shared_ptr<crocoddyl::DifferentialActionModelBase> cloneAsDouble() const override {
    return std::make_shared<DifferentialActionModelUVMS>(*this);
  }
  std::shared_ptr<crocoddyl::DifferentialActionModelBase> cloneAsFloat() const override {
    throw std::runtime_error("DifferentialActionModelUVMS has no float version");
  }
  void print(std::ostream& os) const override {
    os << "DifferentialActionModelUVMS {nx=" << state_->get_nx() << ", nu=" << nu_ << "}";
  }

  const std::shared_ptr<ActuationModelAbstract>& get_actuation() const { return actuation_; }
  const std::shared_ptr<CostModelSum>& get_costs() const { return costs_; }
  pinocchio::ModelTpl<double>& get_pinocchio() const { return *pinocchio_; }
  const VectorXs& get_disturbance() const { return disturbance_; }
  // Whether calc / calcDiff compute the centre of mass and its Jacobian (for Crocoddyl's
  // centre-of-mass residuals; uvms_pin/control/crocoddyl.py sets it from the costs).
  bool get_center_of_mass() const { return center_of_mass_; }
  void set_center_of_mass(bool on) { center_of_mass_ = on; }
  // Whether the costs read only placements and their Jacobians (state, control, frame
  // placement / translation / rotation, centre of mass): then calc runs Pinocchio's
  // forward kinematics of q only and calcDiff computeJointJacobians, not the velocity
  // and acceleration kinematics and their derivatives (uvms_pin/control/crocoddyl.py sets
  // it from the costs' residual types; off, the default, computes everything).
  bool get_placements_only() const { return placements_only_; }
  void set_placements_only(bool on) { placements_only_ = on; }
  void set_disturbance(const VectorXs& d) {
    if (d.size() != disturbance_.size())
      throw std::invalid_argument("disturbance has size " + std::to_string(d.size()) +
                                  ", nv = " + std::to_string(disturbance_.size()));
    if (!d.allFinite()) throw std::invalid_argument("disturbance is not finite");
    disturbance_ = d;
  }

 protected:
  using Base::nu_;
  using Base::state_;

 private:
  std::shared_ptr<uvms::Core> core_;
  std::shared_ptr<ActuationModelAbstract> actuation_;
  std::shared_ptr<CostModelSum> costs_;
  pinocchio::ModelTpl<double>* pinocchio_;
  VectorXs disturbance_;
  bool center_of_mass_ = false;
  bool placements_only_ = false;
};

struct DifferentialActionDataUVMS : public DADAbstract {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  using Base = DADAbstract;
  using JointDataAbstract = crocoddyl::JointDataAbstractTpl<double>;

  explicit DifferentialActionDataUVMS(DifferentialActionModelUVMS* const model)
      : Base(model),
        owner(model),
        pinocchio(pinocchio::DataTpl<double>(model->get_pinocchio())),
        multibody(&pinocchio, model->get_actuation()->createData(),
                  std::make_shared<JointDataAbstract>(model->get_state(),
                                                      model->get_actuation(),
                                                      model->get_nu())),
        costs(model->get_costs()->createData(&multibody)),
        status(uvms::kOK),
        q(model->get_state()->get_nq()),
        zero(VectorXs::Zero(model->get_state()->get_nv())),
        xstatic(model->get_state()->get_nx()),
        tau(model->get_state()->get_nv()),
        da_dq(model->get_state()->get_nv(), model->get_state()->get_nv()),
        da_dv(model->get_state()->get_nv(), model->get_state()->get_nv()),
        Minv(model->get_state()->get_nv(), model->get_state()->get_nv()) {
    multibody.joint->dtau_du.diagonal().setOnes();
    costs->shareMemory(this);
    q.setZero();
    xstatic.setZero();
    tau.setZero();
    da_dq.setZero();
    da_dv.setZero();
    Minv.setZero();
  }
  virtual ~DifferentialActionDataUVMS() = default;

  const DifferentialActionModelUVMS* owner;  // the model whose createData made it
  pinocchio::DataTpl<double> pinocchio;
  crocoddyl::DataCollectorJointActMultibodyTpl<double> multibody;
  std::shared_ptr<crocoddyl::CostDataSumTpl<double>> costs;
  int status;               // the core's status of the last call (codes.hpp)
  VectorXs q;               // x's configuration, its quaternion normalized
  VectorXs zero;            // nv zeros
  VectorXs xstatic;         // [q; 0] (quasiStatic)
  VectorXs tau;             // actuation + disturbance [N, N m]
  RowMatrix da_dq, da_dv;   // the core's outputs (row-major, as its arrays)
  RowMatrix Minv;           // M(q)^-1 (symmetric)
};

// The data of this model (another model's data has other cost data: refused).
inline DifferentialActionDataUVMS* DifferentialActionModelUVMS::data_of(
    const std::shared_ptr<DADAbstract>& data, const Eigen::Ref<const VectorXs>& x,
    const Eigen::Ref<const VectorXs>* u) const {
  if (static_cast<std::size_t>(x.size()) != state_->get_nx())
    throw std::invalid_argument("x has size " + std::to_string(x.size()) + ", nx = " +
                                std::to_string(state_->get_nx()));
  if (u != nullptr && static_cast<std::size_t>(u->size()) != nu_)
    throw std::invalid_argument("u has size " + std::to_string(u->size()) + ", nu = " +
                                std::to_string(nu_));
  Data* d = dynamic_cast<Data*>(data.get());
  if (d == nullptr || d->owner != this)
    throw std::invalid_argument("data was not made by this model's createData()");
  // q, its quaternion normalized when it is unit to 1e-6 (a measured state in float32,
  // a rounded log): the core refuses one further off (BAD_STATE)
  d->q = x.head(static_cast<long>(state_->get_nq()));
  auto quaternion = d->q.segment<4>(3);
  const double n2 = quaternion.squaredNorm();
  if (std::abs(n2 - 1.0) <= 1e-6) quaternion /= std::sqrt(n2);
  return d;
}

// A call that the core refused: the status kept in the data for the Python entries
// (module.cpp) to raise, an infinite cost and zero outputs for Crocoddyl's solvers, which
// reject the trial step. Nothing is thrown: Crocoddyl calls the models inside OpenMP
// loops, which an exception cannot leave.
inline void refused(DifferentialActionDataUVMS* d, int status) {
  d->status = status;
  d->xout.setZero();
  d->cost = std::numeric_limits<double>::infinity();
}

inline void DifferentialActionModelUVMS::calc(const std::shared_ptr<DADAbstract>& data,
                                              const Eigen::Ref<const VectorXs>& x,
                                              const Eigen::Ref<const VectorXs>& u) {
  Data* d = data_of(data, x, &u);
  const long nq = static_cast<long>(state_->get_nq()), nv = static_cast<long>(state_->get_nv());
  const auto v = x.tail(nv);
  actuation_->calc(d->multibody.actuation, x, u);
  d->tau = d->multibody.actuation->tau + disturbance_;
  d->status = core_->forward(as_view<const double>(d->q.data(), nq),
                             as_view<const double>(v.data(), nv),
                             as_view<const double>(d->tau.data(), nv), as_view(d->xout.data(), nv));
  if (d->status != uvms::kOK) return refused(d, d->status);
  if (placements_only_)
    pinocchio::forwardKinematics(*pinocchio_, d->pinocchio, d->q);
  else
    pinocchio::forwardKinematics(*pinocchio_, d->pinocchio, d->q, v, d->xout);
  pinocchio::updateGlobalPlacements(*pinocchio_, d->pinocchio);
  if (center_of_mass_) pinocchio::centerOfMass(*pinocchio_, d->pinocchio, d->q, v, d->xout, false);
  d->multibody.joint->a = d->xout;
  d->multibody.joint->tau = u;
  costs_->calc(d->costs, x, u);
  d->cost = d->costs->cost;
}

inline void DifferentialActionModelUVMS::calc(const std::shared_ptr<DADAbstract>& data,
                                              const Eigen::Ref<const VectorXs>& x) {
  Data* d = data_of(data, x, nullptr);
  const long nv = static_cast<long>(state_->get_nv());
  const auto v = x.tail(nv);
  d->status = uvms::kOK;
  pinocchio::forwardKinematics(*pinocchio_, d->pinocchio, d->q, v, d->zero);
  pinocchio::updateGlobalPlacements(*pinocchio_, d->pinocchio);
  if (center_of_mass_) pinocchio::centerOfMass(*pinocchio_, d->pinocchio, d->q, v, d->zero, false);
  costs_->calc(d->costs, x);
  d->cost = d->costs->cost;
}

inline void DifferentialActionModelUVMS::calcDiff(const std::shared_ptr<DADAbstract>& data,
                                                  const Eigen::Ref<const VectorXs>& x,
                                                  const Eigen::Ref<const VectorXs>& u) {
  Data* d = data_of(data, x, &u);
  const long nq = static_cast<long>(state_->get_nq()), nv = static_cast<long>(state_->get_nv());
  const auto v = x.tail(nv);
  actuation_->calcDiff(d->multibody.actuation, x, u);
  // at the calc's tau (Crocoddyl calls calcDiff after calc at the same x, u; the Python
  // entry runs calc first)
  d->status = core_->forward_derivatives(
      as_view<const double>(d->q.data(), nq), as_view<const double>(v.data(), nv),
      as_view<const double>(d->tau.data(), nv), as_view(d->xout.data(), nv),
      as_view(d->da_dq.data(), nv, nv), as_view(d->da_dv.data(), nv, nv),
      as_view(d->Minv.data(), nv, nv));
  if (d->status != uvms::kOK) {
    d->Fx.setZero();
    d->Fu.setZero();
    return refused(d, d->status);
  }
  d->Fx.leftCols(nv) = d->da_dq;
  d->Fx.rightCols(nv) = d->da_dv;
  d->Fx.noalias() += d->Minv * d->multibody.actuation->dtau_dx;
  d->Fu.noalias() = d->Minv * d->multibody.actuation->dtau_du;
  if (placements_only_)
    pinocchio::computeJointJacobians(*pinocchio_, d->pinocchio, d->q);
  else
    pinocchio::computeForwardKinematicsDerivatives(*pinocchio_, d->pinocchio, d->q, v, d->xout);
  if (center_of_mass_) pinocchio::jacobianCenterOfMass(*pinocchio_, d->pinocchio, d->q, false);
  d->multibody.joint->da_dx = d->Fx;
  d->multibody.joint->da_du = d->Fu;
  costs_->calcDiff(d->costs, x, u);
}

inline void DifferentialActionModelUVMS::calcDiff(const std::shared_ptr<DADAbstract>& data,
                                                  const Eigen::Ref<const VectorXs>& x) {
  Data* d = data_of(data, x, nullptr);
  const long nv = static_cast<long>(state_->get_nv());
  pinocchio::computeForwardKinematicsDerivatives(*pinocchio_, d->pinocchio, d->q, x.tail(nv),
                                                 d->zero);
  if (center_of_mass_) pinocchio::jacobianCenterOfMass(*pinocchio_, d->pinocchio, d->q, false);
  costs_->calcDiff(d->costs, x);
}

inline std::shared_ptr<DADAbstract> DifferentialActionModelUVMS::createData() {
  return std::allocate_shared<Data>(Eigen::aligned_allocator<Data>(), this);
}

// As Crocoddyl's: the control that holds x's configuration still at zero velocity.
inline void DifferentialActionModelUVMS::quasiStatic(const std::shared_ptr<DADAbstract>& data,
                                                     Eigen::Ref<VectorXs> u,
                                                     const Eigen::Ref<const VectorXs>& x,
                                                     const std::size_t, const Scalar) {
  if (static_cast<std::size_t>(u.size()) != nu_)
    throw std::invalid_argument("u has size " + std::to_string(u.size()) + ", nu = " +
                                std::to_string(nu_));
  Data* d = data_of(data, x, nullptr);
  const long nq = static_cast<long>(state_->get_nq()), nv = static_cast<long>(state_->get_nv());
  d->status = core_->bias(as_view<const double>(d->q.data(), nq),
                          as_view<const double>(d->zero.data(), nv), as_view(d->tau.data(), nv));
  if (d->status != uvms::kOK) {
    u.setZero();
    return refused(d, d->status);
  }
  d->tau -= disturbance_;
  d->xstatic.head(nq) = d->q;
  d->xstatic.tail(nv).setZero();
  actuation_->commands(d->multibody.actuation, d->xstatic, d->tau);
  u = d->multibody.actuation->u;
}

inline bool DifferentialActionModelUVMS::checkData(const std::shared_ptr<DADAbstract>& data) {
  const auto d = std::dynamic_pointer_cast<Data>(data);
  return d != nullptr && d->owner == this;  // another model's data has other cost data
}

}  // namespace uvms_croc
