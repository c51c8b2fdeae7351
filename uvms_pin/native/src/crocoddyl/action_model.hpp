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

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <crocoddyl/core/actuation-base.hpp>
#include <crocoddyl/core/costs/cost-sum.hpp>
#include <crocoddyl/core/diff-action-base.hpp>
#include <crocoddyl/multibody/data/multibody.hpp>
#include <crocoddyl/multibody/states/multibody.hpp>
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

// A core status other than OK as an exception (Crocoddyl's solvers treat a throwing calc
// as a rejected trial step).
inline void check_status(int status, const char* what) {
  if (status == uvms::kOK) return;
  static const char* names[] = {"OK", "BAD_STATE", "NOT_POSITIVE_DEFINITE", "DIVERGED",
                                "NOT_FINITE", "BAD_ARRAY", "JOINT_LIMIT", "STAGE_ROTATION"};
  const char* name = status >= 0 && status < 8 ? names[status] : "unknown";
  throw std::runtime_error(std::string("DifferentialActionModelUVMS.") + what +
                           ": the compiled core returned " + name +
                           (status == uvms::kBAD_STATE
                                ? " (q or v not finite, or the quaternion not unit)"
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
    if (actuation_->get_state() != state_ && actuation_->get_state()->get_nx() != state_->get_nx())
      throw std::invalid_argument("the actuation's state is not the costs' state");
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
        tau(model->get_state()->get_nv()),
        da_dq(model->get_state()->get_nv(), model->get_state()->get_nv()),
        da_dv(model->get_state()->get_nv(), model->get_state()->get_nv()),
        Minv(model->get_state()->get_nv(), model->get_state()->get_nv()) {
    multibody.joint->dtau_du.diagonal().setOnes();
    costs->shareMemory(this);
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
  VectorXs tau;             // actuation + disturbance [N, N m]
  RowMatrix da_dq, da_dv;   // the core's outputs (row-major, as its arrays)
  RowMatrix Minv;           // M(q)^-1 (symmetric)
};

inline void DifferentialActionModelUVMS::calc(const std::shared_ptr<DADAbstract>& data,
                                              const Eigen::Ref<const VectorXs>& x,
                                              const Eigen::Ref<const VectorXs>& u) {
  if (static_cast<std::size_t>(x.size()) != state_->get_nx())
    throw std::invalid_argument("x has size " + std::to_string(x.size()) + ", nx = " +
                                std::to_string(state_->get_nx()));
  if (static_cast<std::size_t>(u.size()) != nu_)
    throw std::invalid_argument("u has size " + std::to_string(u.size()) + ", nu = " +
                                std::to_string(nu_));
  Data* d = static_cast<Data*>(data.get());
  const long nq = static_cast<long>(state_->get_nq()), nv = static_cast<long>(state_->get_nv());
  const VectorXs q = x.head(nq), v = x.tail(nv);
  actuation_->calc(d->multibody.actuation, x, u);
  d->tau = d->multibody.actuation->tau + disturbance_;
  const int status = core_->forward(as_view(q.data(), nq), as_view(v.data(), nv),
                                    as_view<const double>(d->tau.data(), nv),
                                    as_view(d->xout.data(), nv));
  if (status == uvms::kNOT_FINITE) {
    // finite x and u whose dynamics overflow float64 (a line-search trial far out): an
    // infinite cost, which Crocoddyl's solvers reject, as the Python model did
    d->xout.setZero();
    d->cost = std::numeric_limits<double>::infinity();
    return;
  }
  check_status(status, "calc");
  pinocchio::forwardKinematics(*pinocchio_, d->pinocchio, q, v, d->xout);
  pinocchio::updateGlobalPlacements(*pinocchio_, d->pinocchio);
  d->multibody.joint->a = d->xout;
  d->multibody.joint->tau = u;
  costs_->calc(d->costs, x, u);
  d->cost = d->costs->cost;
}

inline void DifferentialActionModelUVMS::calc(const std::shared_ptr<DADAbstract>& data,
                                              const Eigen::Ref<const VectorXs>& x) {
  if (static_cast<std::size_t>(x.size()) != state_->get_nx())
    throw std::invalid_argument("x has size " + std::to_string(x.size()) + ", nx = " +
                                std::to_string(state_->get_nx()));
  Data* d = static_cast<Data*>(data.get());
  const long nq = static_cast<long>(state_->get_nq()), nv = static_cast<long>(state_->get_nv());
  const VectorXs q = x.head(nq), v = x.tail(nv);
  pinocchio::forwardKinematics(*pinocchio_, d->pinocchio, q, v);
  pinocchio::updateGlobalPlacements(*pinocchio_, d->pinocchio);
  costs_->calc(d->costs, x);
  d->cost = d->costs->cost;
}

inline void DifferentialActionModelUVMS::calcDiff(const std::shared_ptr<DADAbstract>& data,
                                                  const Eigen::Ref<const VectorXs>& x,
                                                  const Eigen::Ref<const VectorXs>& u) {
  if (static_cast<std::size_t>(x.size()) != state_->get_nx())
    throw std::invalid_argument("x has size " + std::to_string(x.size()) + ", nx = " +
                                std::to_string(state_->get_nx()));
  if (static_cast<std::size_t>(u.size()) != nu_)
    throw std::invalid_argument("u has size " + std::to_string(u.size()) + ", nu = " +
                                std::to_string(nu_));
  Data* d = static_cast<Data*>(data.get());
  const long nq = static_cast<long>(state_->get_nq()), nv = static_cast<long>(state_->get_nv());
  const VectorXs q = x.head(nq), v = x.tail(nv);
  actuation_->calcDiff(d->multibody.actuation, x, u);
  // at the calc's tau (the actuation's calc ran with the same x, u before calcDiff)
  check_status(core_->forward_derivatives(
                   as_view(q.data(), nq), as_view(v.data(), nv),
                   as_view<const double>(d->tau.data(), nv), as_view(d->xout.data(), nv),
                   as_view(d->da_dq.data(), nv, nv), as_view(d->da_dv.data(), nv, nv),
                   as_view(d->Minv.data(), nv, nv)),
               "calcDiff");
  d->Fx.leftCols(nv) = d->da_dq;
  d->Fx.rightCols(nv) = d->da_dv;
  d->Fx.noalias() += d->Minv * d->multibody.actuation->dtau_dx;
  d->Fu.noalias() = d->Minv * d->multibody.actuation->dtau_du;
  pinocchio::computeForwardKinematicsDerivatives(*pinocchio_, d->pinocchio, q, v, d->xout);
  d->multibody.joint->da_dx = d->Fx;
  d->multibody.joint->da_du = d->Fu;
  costs_->calcDiff(d->costs, x, u);
}

inline void DifferentialActionModelUVMS::calcDiff(const std::shared_ptr<DADAbstract>& data,
                                                  const Eigen::Ref<const VectorXs>& x) {
  if (static_cast<std::size_t>(x.size()) != state_->get_nx())
    throw std::invalid_argument("x has size " + std::to_string(x.size()) + ", nx = " +
                                std::to_string(state_->get_nx()));
  Data* d = static_cast<Data*>(data.get());
  const long nq = static_cast<long>(state_->get_nq()), nv = static_cast<long>(state_->get_nv());
  const VectorXs q = x.head(nq), v = x.tail(nv);
  pinocchio::computeForwardKinematicsDerivatives(*pinocchio_, d->pinocchio, q, v,
                                                 VectorXs::Zero(nv));
  costs_->calcDiff(d->costs, x);
}

inline std::shared_ptr<DADAbstract> DifferentialActionModelUVMS::createData() {
  return std::allocate_shared<Data>(Eigen::aligned_allocator<Data>(), this);
}

inline void DifferentialActionModelUVMS::quasiStatic(const std::shared_ptr<DADAbstract>& data,
                                                     Eigen::Ref<VectorXs> u,
                                                     const Eigen::Ref<const VectorXs>& x,
                                                     const std::size_t, const Scalar) {
  if (static_cast<std::size_t>(x.size()) != state_->get_nx())
    throw std::invalid_argument("x has size " + std::to_string(x.size()) + ", nx = " +
                                std::to_string(state_->get_nx()));
  if (static_cast<std::size_t>(u.size()) != nu_)
    throw std::invalid_argument("u has size " + std::to_string(u.size()) + ", nu = " +
                                std::to_string(nu_));
  Data* d = static_cast<Data*>(data.get());
  const long nq = static_cast<long>(state_->get_nq()), nv = static_cast<long>(state_->get_nv());
  const VectorXs q = x.head(nq), v = x.tail(nv);
  check_status(core_->bias(as_view(q.data(), nq), as_view(v.data(), nv),
                           as_view(d->tau.data(), nv)),
               "quasiStatic");
  d->tau -= disturbance_;
  actuation_->commands(d->multibody.actuation, x, d->tau);
  u = d->multibody.actuation->u;
}

inline bool DifferentialActionModelUVMS::checkData(const std::shared_ptr<DADAbstract>& data) {
  const auto d = std::dynamic_pointer_cast<Data>(data);
  return d != nullptr && d->owner == this;  // another model's data has other cost data
}

}  // namespace uvms_croc
