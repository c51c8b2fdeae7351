// Thrusters on any link of a UVMS as a Crocoddyl actuation model, compiled: a subclass
// of crocoddyl::ActuationModelAbstract with u = [f; tau_joints], f the thruster forces [N]
// (n_thrusters) and tau_joints the joint torques [N m] (nv - 6):
//
//   tau = B(q) f + [0; tau_joints],   B(q)[:, k] = J_jk(q)^T w_k
//
// with w_k the wrench of a unit force of thruster k about its joint j_k's origin, in that
// joint's frame (the force d_k at p_k: [d_k; p_k x d_k], placed from the thruster's link
// frame into the joint's), and J_j the joint's LOCAL Jacobian (principle of virtual work;
// uvms_pin.model.thruster_geometry.ThrusterGeometry.generalized_matrix is the Python
// specification). Thrusters on the vehicle joint have the constant column w_k (the free
// flyer's LOCAL Jacobian is [I 0]), so B is constant when every thruster is on the vehicle.
//
// Its derivative: d(B(q) f)/dq = d(sum_k f_k J_jk^T w_k)/dq is minus the dtau/dq of the
// RNEA of a gravity-free copy of the model at v = a = 0 with the external forces
// fext_j = sum_(k on j) f_k w_k (pinocchio::computeRNEADerivatives: tau = -sum J_j^T fext_j
// there), in the tangent of q as Crocoddyl's dtau_dx; dtau/dv = 0.
#pragma once

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <crocoddyl/core/actuation-base.hpp>
#include <crocoddyl/multibody/states/multibody.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>

namespace uvms_croc {

using ActuationDataAbstract = crocoddyl::ActuationDataAbstractTpl<double>;

struct ActuationDataThrustersUVMS;

class ActuationModelThrustersUVMS : public crocoddyl::ActuationModelAbstractTpl<double> {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  using Base = crocoddyl::ActuationModelAbstractTpl<double>;
  using Data = ActuationDataThrustersUVMS;
  using StateMultibody = crocoddyl::StateMultibodyTpl<double>;

  // joints (n_thrusters): each thruster's joint index; wrenches (6, n_thrusters): w_k in
  // its joint's frame, linear first; lower/upper (n_thrusters + nv - 6): the bounds of u.
  ActuationModelThrustersUVMS(std::shared_ptr<StateMultibody> state,
                              const std::vector<int>& joints, const Eigen::MatrixXd& wrenches,
                              const Eigen::VectorXd& lower, const Eigen::VectorXd& upper)
      : Base(state, checked_nu(state, joints, wrenches, lower, upper)),
        joints_(joints),
        wrenches_(wrenches),
        free_model_(*state->get_pinocchio()) {
    const auto& model = *state->get_pinocchio();
    const long nv = model.nv, n = static_cast<long>(joints.size());
    constant_ = true;
    for (int j : joints)
      if (j != 1) constant_ = false;
    free_model_.gravity.setZero();
    B_constant_ = Eigen::MatrixXd::Zero(nv, n);
    for (long k = 0; k < n; ++k)
      if (joints_[k] == 1) B_constant_.block(0, k, 6, 1) = wrenches_.col(k);
    Base::u_lb_ = lower;
    Base::u_ub_ = upper;
  }

  // nu = n_thrusters + nv - 6 of valid arguments (checked before the base is built).
  static std::size_t checked_nu(const std::shared_ptr<StateMultibody>& state,
                                const std::vector<int>& joints, const Eigen::MatrixXd& wrenches,
                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    if (!state || !state->get_pinocchio())
      throw std::invalid_argument("thruster actuation: state must be a StateMultibody");
    const auto& model = *state->get_pinocchio();
    if (model.nv < 6 || model.njoints < 2 || model.joints[1].nv() != 6)
      throw std::invalid_argument("thruster actuation: the model's root is not a free flyer");
    const long n = static_cast<long>(joints.size());
    const long nu = n + model.nv - 6;
    if (wrenches.rows() != 6 || wrenches.cols() != n)
      throw std::invalid_argument("thruster actuation: wrenches must be (6, " +
                                  std::to_string(n) + "), got (" +
                                  std::to_string(wrenches.rows()) + ", " +
                                  std::to_string(wrenches.cols()) + ")");
    if (!wrenches.allFinite())
      throw std::invalid_argument("thruster actuation: wrenches must be finite");
    if (lower.size() != nu || upper.size() != nu)
      throw std::invalid_argument("thruster actuation: lower and upper must have nu = " +
                                  std::to_string(nu) + " entries");
    for (long k = 0; k < nu; ++k)
      if (std::isnan(lower[k]) || std::isnan(upper[k]) || lower[k] > upper[k])
        throw std::invalid_argument("thruster actuation: bounds of u[" + std::to_string(k) +
                                    "] are not an interval (lower <= upper)");
    for (int j : joints)
      if (j < 1 || j >= model.njoints)
        throw std::invalid_argument("thruster actuation: joint " + std::to_string(j) +
                                    " is not a joint of the model");
    return static_cast<std::size_t>(nu);
  }
  virtual ~ActuationModelThrustersUVMS() = default;

  void calc(const std::shared_ptr<ActuationDataAbstract>& data,
            const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u) override;
  void calcDiff(const std::shared_ptr<ActuationDataAbstract>& data,
                const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u) override;
  void commands(const std::shared_ptr<ActuationDataAbstract>& data,
                const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& tau) override;
  void torqueTransform(const std::shared_ptr<ActuationDataAbstract>& data,
                       const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& u) override;
  std::shared_ptr<ActuationDataAbstract> createData() override;

  std::shared_ptr<crocoddyl::ActuationModelBase> cloneAsDouble() const override {
    return std::make_shared<ActuationModelThrustersUVMS>(*this);
  }
  std::shared_ptr<crocoddyl::ActuationModelBase> cloneAsFloat() const override {
    throw std::runtime_error("ActuationModelThrustersUVMS has no float version");
  }
  void print(std::ostream& os) const override {
    os << "ActuationModelThrustersUVMS {nu=" << nu_ << ", thrusters=" << joints_.size()
       << (constant_ ? ", B constant" : ", B(q)") << "}";
  }

  std::size_t get_n_thrusters() const { return joints_.size(); }
  bool is_constant() const { return constant_; }
  const pinocchio::ModelTpl<double>& get_pinocchio() const {
    return *std::static_pointer_cast<StateMultibody>(state_)->get_pinocchio();
  }
  const pinocchio::ModelTpl<double>& get_free_model() const { return free_model_; }

  // B(q) into B (nv, n_thrusters), with the joint Jacobians of q computed in `pd`.
  void matrix(pinocchio::DataTpl<double>& pd, const Eigen::Ref<const Eigen::VectorXd>& q,
              Eigen::MatrixXd& B, Eigen::MatrixXd& J) const {
    B = B_constant_;
    if (constant_) return;
    const auto& model = get_pinocchio();
    pinocchio::computeJointJacobians(model, pd, q);
    for (std::size_t k = 0; k < joints_.size(); ++k) {
      if (joints_[k] == 1) continue;
      J.setZero();
      pinocchio::getJointJacobian(model, pd, joints_[k], pinocchio::LOCAL, J);
      B.col(static_cast<long>(k)).noalias() = J.transpose() * wrenches_.col(static_cast<long>(k));
    }
  }

 protected:
  using Base::nu_;
  using Base::state_;

 private:
  std::vector<int> joints_;
  Eigen::MatrixXd wrenches_;
  pinocchio::ModelTpl<double> free_model_;  // gravity zero: RNEA = -J^T fext at v = a = 0
  Eigen::MatrixXd B_constant_;
  bool constant_ = true;

  friend struct ActuationDataThrustersUVMS;
  void check_sizes(const Eigen::Ref<const Eigen::VectorXd>& x, long nu) const {
    if (static_cast<std::size_t>(x.size()) != state_->get_nx())
      throw std::invalid_argument("x has size " + std::to_string(x.size()) + ", nx = " +
                                  std::to_string(state_->get_nx()));
    if (static_cast<std::size_t>(nu) != nu_)
      throw std::invalid_argument("u has size " + std::to_string(nu) + ", nu = " +
                                  std::to_string(nu_));
  }
  void thrust_derivative(Data* d, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& f) const;
};

struct ActuationDataThrustersUVMS : public ActuationDataAbstract {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  using Base = ActuationDataAbstract;

  explicit ActuationDataThrustersUVMS(ActuationModelThrustersUVMS* const model)
      : Base(model),
        pinocchio(model->get_pinocchio()),
        free(model->get_free_model()),
        fext(static_cast<std::size_t>(model->get_pinocchio().njoints),
             pinocchio::ForceTpl<double>::Zero()),
        B(model->get_pinocchio().nv, static_cast<long>(model->get_n_thrusters())),
        J(6, model->get_pinocchio().nv),
        zero(Eigen::VectorXd::Zero(model->get_pinocchio().nv)) {
    B.setZero();
    J.setZero();
  }
  virtual ~ActuationDataThrustersUVMS() = default;

  pinocchio::DataTpl<double> pinocchio;  // the joint Jacobians of B(q)
  pinocchio::DataTpl<double> free;       // the RNEA derivatives of dB/dq f
  pinocchio::container::aligned_vector<pinocchio::ForceTpl<double>> fext;
  Eigen::MatrixXd B, J;
  Eigen::VectorXd zero;
};

inline void ActuationModelThrustersUVMS::calc(const std::shared_ptr<ActuationDataAbstract>& data,
                                              const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const Eigen::Ref<const Eigen::VectorXd>& u) {
  check_sizes(x, u.size());
  Data* d = static_cast<Data*>(data.get());
  const long n = static_cast<long>(joints_.size()), nv = get_pinocchio().nv;
  matrix(d->pinocchio, x.head(get_pinocchio().nq), d->B, d->J);
  d->tau.noalias() = d->B * u.head(n);
  d->tau.tail(nv - 6) += u.tail(nv - 6);
}

inline void ActuationModelThrustersUVMS::thrust_derivative(
    Data* d, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& f) const {
  for (auto& force : d->fext) force.setZero();
  for (std::size_t k = 0; k < joints_.size(); ++k)
    if (joints_[k] != 1)
      d->fext[static_cast<std::size_t>(joints_[k])].toVector() +=
          f[static_cast<long>(k)] * wrenches_.col(static_cast<long>(k));
  pinocchio::computeRNEADerivatives(free_model_, d->free, q, d->zero, d->zero, d->fext);
}

inline void ActuationModelThrustersUVMS::calcDiff(
    const std::shared_ptr<ActuationDataAbstract>& data,
    const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u) {
  check_sizes(x, u.size());
  Data* d = static_cast<Data*>(data.get());
  const long n = static_cast<long>(joints_.size()), nv = get_pinocchio().nv;
  // d->B is calc's B(q) (Crocoddyl calls calcDiff after calc at the same x, u)
  d->dtau_du.leftCols(n) = d->B;
  d->dtau_du.rightCols(nv - 6).setZero();
  d->dtau_du.bottomRightCorner(nv - 6, nv - 6).setIdentity();
  if (constant_) return;  // dtau_dx stays zero (set so by the data's constructor)
  thrust_derivative(d, x.head(get_pinocchio().nq), u.head(n));
  d->dtau_dx.leftCols(nv) = -d->free.dtau_dq;  // full (only dtau/da is upper-triangular)
}

inline void ActuationModelThrustersUVMS::commands(
    const std::shared_ptr<ActuationDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>& x,
    const Eigen::Ref<const Eigen::VectorXd>& tau) {
  if (tau.size() != get_pinocchio().nv)
    throw std::invalid_argument("tau has size " + std::to_string(tau.size()) + ", nv = " +
                                std::to_string(get_pinocchio().nv));
  torqueTransform(data, x, tau);
  data->u.noalias() = data->Mtau * tau;
}

inline void ActuationModelThrustersUVMS::torqueTransform(
    const std::shared_ptr<ActuationDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>& x,
    const Eigen::Ref<const Eigen::VectorXd>&) {
  check_sizes(x, static_cast<long>(nu_));
  Data* d = static_cast<Data*>(data.get());
  const long n = static_cast<long>(joints_.size()), nv = get_pinocchio().nv;
  matrix(d->pinocchio, x.head(get_pinocchio().nq), d->B, d->J);
  Eigen::MatrixXd S(nv, nu_);
  S.leftCols(n) = d->B;
  S.rightCols(nv - 6).setZero();
  S.bottomRightCorner(nv - 6, nv - 6).setIdentity();
  d->Mtau = S.completeOrthogonalDecomposition().pseudoInverse();
}

inline std::shared_ptr<ActuationDataAbstract> ActuationModelThrustersUVMS::createData() {
  return std::allocate_shared<Data>(Eigen::aligned_allocator<Data>(), this);
}

}  // namespace uvms_croc
