// The compiled constrained step (constrained_step.hpp) and its binding, in its own
// translation unit: Pinocchio's constraint models and ADMM compile in parallel with the
// rest of the core.
#include "constrained_step.hpp"

#include <algorithm>
#include <cstring>
#include <exception>
#include <string>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include "bind.hpp"
#include "core_build.hpp"  // need, read_placement

namespace uvms {

namespace {

pin::SE3 placement_row(const double* row) { return read_placement(row, row + 9); }

}  // namespace

ConstrainedStep::ConstrainedStep(Core& core, InInts kinds, InInts joints, In frames,
                                 In targets, In planes, InInts point_start, In points,
                                 In settings)
    : model_(core.model()), hm_(core.hydro()), ws_(core.model()) {
  const std::ptrdiff_t n = kinds.size();
  need(joints.size() == n && frames.size() == 12 * n && targets.size() == 12 * n &&
           planes.size() == 15 * n && point_start.size() == n + 1 && settings.size() == 6 &&
           point_start.data[0] == 0 && points.size() == 3 * point_start.data[n],
       "constrained step sizes");
  kp_ = settings.data[0];
  tolerance_ = settings.data[1];
  max_iterations_ = static_cast<int>(settings.data[2]);
  rank_tolerance_ = settings.data[3];
  impact_tolerance_ = settings.data[4];
  warm_start_ = settings.data[5] != 0.0;
  for (std::ptrdiff_t k = 0; k < point_start.data[n]; ++k)
    points_.emplace_back(points.data[3 * k], points.data[3 * k + 1], points.data[3 * k + 2]);
  int row = 0;
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Spec s;
    s.kind = static_cast<int>(kinds.data[i]);
    s.joint = static_cast<int>(joints.data[i]);
    need(s.kind >= kWELD && s.kind <= kCONTACT && s.joint >= 1 && s.joint < model_.njoints,
         "constraint kind or joint");
    s.frame = placement_row(frames.data + 12 * i);
    s.target = placement_row(targets.data + 12 * i);
    const double* plane = planes.data + 15 * i;
    s.normal = Eigen::Vector3d(plane[0], plane[1], plane[2]);
    s.offset = plane[3];
    s.mu = plane[4];
    s.margin = plane[5];
    read_matrix<3, 3>(plane + 6, s.rotation);
    s.first_point = static_cast<int>(point_start.data[i]);
    s.n_points = static_cast<int>(point_start.data[i + 1] - point_start.data[i]);
    s.first_model = static_cast<int>(all_models_.size());
    s.first_row = row;
    s.force_offset = force_size_;
    const pin::JointIndex j = static_cast<pin::JointIndex>(s.joint);
    if (s.kind == kWELD) {  // the twist of c2 relative to c1, in c1 (6 rows)
      all_models_.emplace_back(pin::FrameAnchorConstraintModel(model_, 0, s.target, j, s.frame));
      force_size_ += 6;
    } else if (s.kind == kANCHOR) {  // c1 world-aligned at the anchor (3 rows)
      need(s.n_points == 1, "an anchor's point");
      const pin::SE3 c2 = s.frame * pin::SE3(Eigen::Matrix3d::Identity(), points_[s.first_point]);
      all_models_.emplace_back(pin::PointAnchorConstraintModel(
          model_, 0, pin::SE3(Eigen::Matrix3d::Identity(), s.target.translation()), j, c2));
      force_size_ += 3;
    } else {  // a point on the plane (its c1 set per step), the normal row last
      need(s.n_points >= 1 && s.mu >= 0.0, "a contact's points or friction");
      unilateral_ = true;
      for (int p = 0; p < s.n_points; ++p) {
        const pin::SE3 c2 =
            s.frame * pin::SE3(Eigen::Matrix3d::Identity(), points_[s.first_point + p]);
        pin::PointContactConstraintModel c(model_, 0, pin::SE3::Identity(), j, c2);
        c.setFriction(s.mu);
        all_models_.emplace_back(c);
      }
      force_size_ += 3 * s.n_points;
    }
    s.n_models = static_cast<int>(all_models_.size()) - s.first_model;
    for (int m = s.first_model; m < s.first_model + s.n_models; ++m) {
      model_rows_.push_back(row);
      row += all_models_[m].residualSize();
    }
    specs_.push_back(s);
  }
  rows_max_ = row;
  gaps_.assign(points_.size(), 0.0);
  point_active_.assign(points_.size(), 0);
  last_active_.assign(points_.size(), 0);
  models_.reserve(all_models_.size());
  datas_.reserve(all_models_.size());
  active_index_.reserve(all_models_.size());
  active_contact_.reserve(all_models_.size());
  const int nv = model_.nv;
  M_.setZero(nv, nv);
  h_.setZero(nv);
  x_.setZero(nv);
  v_free_.setZero(nv);
  v1_.setZero(nv);
  q1_.setZero(model_.nq);
  zeros_.setZero(nv);
  lam_all_.setZero(rows_max_);
  llt_M_ = Eigen::LLT<MatrixX>(nv);
  admm_settings_.max_iterations = static_cast<std::size_t>(max_iterations_);
  admm_settings_.absolute_feasibility_tol = tolerance_;
  admm_settings_.absolute_complementarity_tol = tolerance_;
  admm_settings_.relative_feasibility_tol = 0.0;
  admm_settings_.relative_complementarity_tol = 0.0;
}

void ConstrainedStep::activate() {
  const Data& data = ws_.data;
  for (const Spec& s : specs_) {
    if (s.kind != kCONTACT) continue;
    const pin::SE3 oMf = data.oMi[s.joint] * s.frame;
    for (int p = 0; p < s.n_points; ++p) {
      const int k = s.first_point + p;
      const Eigen::Vector3d p_W = oMf.act(points_[k]);
      gaps_[k] = s.normal.dot(p_W) - s.offset;
      point_active_[k] = gaps_[k] <= s.margin ? 1 : 0;
    }
  }
  if (!have_pattern_ || point_active_ != last_active_) {  // the active list anew
    models_.clear();
    datas_.clear();
    active_index_.clear();
    active_contact_.clear();
    rows_ = 0;
    for (const Spec& s : specs_)
      for (int m = 0; m < s.n_models; ++m) {
        if (s.kind == kCONTACT && !point_active_[s.first_point + m]) continue;
        models_.push_back(all_models_[s.first_model + m]);
        datas_.push_back(models_.back().createData());
        active_index_.push_back(s.first_model + m);
        active_contact_.push_back(s.kind == kCONTACT ? 1 : 0);
        rows_ += models_.back().residualSize();
      }
    const int nv = model_.nv;
    J_.setZero(rows_, nv);
    MinvJT_.setZero(nv, rows_);
    G_.setZero(rows_, rows_);
    e_.setZero(rows_);
    g_.setZero(rows_);
    lam_.setZero(rows_);
    guess_.setZero(rows_);
    u_.setZero(rows_);
    llt_G_ = Eigen::LLT<MatrixX>(rows_);
    svd_ = Eigen::JacobiSVD<MatrixX>(rows_, nv);
    last_active_ = point_active_;
    have_pattern_ = true;
  }
  // a contact point's c1: its projection on the plane, the plane's contact frame
  std::size_t a = 0;
  for (const Spec& s : specs_)
    for (int m = 0; m < s.n_models; ++m) {
      if (s.kind == kCONTACT && !point_active_[s.first_point + m]) continue;
      if (s.kind == kCONTACT) {
        const int k = s.first_point + m;
        const pin::SE3 oMf = data.oMi[s.joint] * s.frame;
        auto& c = boost::get<pin::PointContactConstraintModel>(models_[a].toVariant());
        c.joint1_placement = pin::SE3(s.rotation, oMf.act(points_[k]) - gaps_[k] * s.normal);
      }
      ++a;
    }
}

bool ConstrainedStep::solve_admm(bool warm) {
  if (warm)
    result_.setConstraintImpulseGuess(guess_);
  else
    result_.clearConstraintImpulseGuess();
  const double tolerance = warm ? kWarmTolerance * tolerance_ : tolerance_;
  admm_settings_.absolute_feasibility_tol = tolerance;
  admm_settings_.absolute_complementarity_tol = tolerance;
  try {
    solver_.solve(delassus_, g_, models_, datas_, admm_settings_, result_);
    result_.retrievePrimalSolution(lam_);
    return result_.converged && lam_.allFinite();
  } catch (const std::exception&) {  // Pinocchio's checks: reported, never thrown on
    return false;
  }
}

bool ConstrainedStep::impact() const {
  double violation = 0.0;
  int row = 0;
  for (std::size_t a = 0; a < models_.size(); ++a) {
    const int size = models_[a].residualSize();
    const bool contact = active_contact_[a] != 0;
    for (int r = 0; r < size; ++r) {
      const double u = u_[row + r];
      if (!contact)
        violation = std::max(violation, std::abs(u));
      else if (r == 2)  // the normal row is each point's last
        violation = std::max(violation, -std::min(u, 0.0));
    }
    row += size;
  }
  return violation > impact_tolerance_;
}

void ConstrainedStep::write_forces(double dt, double* forces) const {
  const Data& data = ws_.data;
  std::fill(forces, forces + force_size_, 0.0);
  std::size_t a = 0;
  int row = 0;
  for (const Spec& s : specs_) {
    double* out = forces + s.force_offset;
    for (int m = 0; m < s.n_models; ++m) {
      if (s.kind == kCONTACT && !point_active_[s.first_point + m]) continue;
      const int size = models_[a].residualSize();
      if (s.kind == kWELD) {  // the wrench at the frame, LOCAL: (c1Mc2's action)^T lam
        const Eigen::Matrix<double, 6, 1> lam = lam_.segment<6>(row) / dt;  // the mean
        const pin::SE3 c1Mc2 = s.target.actInv(data.oMi[s.joint] * s.frame);
        Eigen::Map<Eigen::Matrix<double, 6, 1>> wrench(out);
        wrench.noalias() = c1Mc2.toActionMatrix().transpose() * lam;
      } else {  // an anchor's world force; a contact's, from the plane's contact frame
        const Eigen::Vector3d lam = lam_.segment<3>(row) / dt;
        Eigen::Map<Eigen::Vector3d> force(out + (s.kind == kANCHOR ? 0 : 3 * m));
        force.noalias() = s.kind == kANCHOR ? lam : Eigen::Vector3d(s.rotation * lam);
      }
      row += size;
      ++a;
    }
  }
}

int ConstrainedStep::run(const double* q, const double* v, const double* tau, double dt,
                         double* info) {
  using Alg = Algorithms<double>;
  const int nq = model_.nq, nv = model_.nv;
  for (int k = 0; k < nv; ++k)
    if (!std::isfinite(tau[k])) return kBAD_STATE;
  int status = Alg::mass_matrix(model_, hm_, ws_, q, M_.data());  // symmetric: any layout
  if (status != kOK) return status;
  status = Alg::inverse(model_, hm_, ws_, q, v, zeros_.data(), h_.data());
  if (status != kOK) return status;
  llt_M_.compute(M_);
  if (llt_M_.info() != Eigen::Success) return kNOT_POSITIVE_DEFINITE;
  const Eigen::Map<const VectorX> qm(q, nq), vm(v, nv), taum(tau, nv);
  x_ = taum - h_;
  llt_M_.solveInPlace(x_);
  v_free_ = vm + dt * x_;
  // the rows at q (Pinocchio's models: forwardKinematics at (q, v, 0), the Jacobians)
  Data& data = ws_.data;
  pin::forwardKinematics(model_, data, qm, vm, zeros_);
  pin::computeJointJacobians(model_, data);
  activate();
  const int m = rows_;
  info[kINFO_ROWS] = m;
  if (m > 0) {
    int row = 0;
    for (std::size_t a = 0; a < models_.size(); ++a) {
      models_[a].calc(model_, data, datas_[a]);
      const int size = models_[a].residualSize();
      const auto& d = datas_[a].toVariant();
      e_.segment(row, size).setZero();  // a contact: its penetration, set below
      if (const auto* w = boost::get<pin::FrameAnchorConstraintData>(&d)) {
        e_.segment(row, size) = w->constraint_position_error;
      } else if (const auto* p = boost::get<pin::PointAnchorConstraintData>(&d)) {
        e_.segment(row, size) = p->constraint_position_error;
      }
      row += size;
    }
    // the contacts' penetration: min(gap, 0) on each active point's normal row
    std::size_t a = 0;
    row = 0;
    for (const Spec& s : specs_)
      for (int k = 0; k < s.n_models; ++k) {
        if (s.kind == kCONTACT && !point_active_[s.first_point + k]) continue;
        if (s.kind == kCONTACT) e_[row + 2] = std::min(gaps_[s.first_point + k], 0.0);
        row += models_[a].residualSize();
        ++a;
      }
    pin::getConstraintsJacobian(model_, data, models_, datas_, J_);
    g_.noalias() = J_ * v_free_;
    g_ += std::sqrt(kp_) * e_;
    MinvJT_ = J_.transpose();
    llt_M_.solveInPlace(MinvJT_);
    G_.noalias() = J_ * MinvJT_;
    if (unilateral_) {
      delassus_.rebuild(G_);
      row = 0;
      for (std::size_t b = 0; b < models_.size(); ++b) {  // the last step's impulse
        const int size = models_[b].residualSize();
        guess_.segment(row, size) = lam_all_.segment(model_rows_[active_index_[b]], size);
        row += size;
      }
      // warm: from the last impulse, to kWarmTolerance of the tolerance (module
      // comment); not converged (or cold): from zero, to the tolerance (the Python step)
      bool converged = warm_start_ && solve_admm(true);
      double iterations = warm_start_ ? static_cast<double>(result_.iterations) : 0.0;
      if (!converged) {
        converged = solve_admm(false);
        iterations += static_cast<double>(result_.iterations);
      }
      info[kINFO_ADMM] = 1.0;
      info[kINFO_ITERATIONS] = iterations;
      info[kINFO_RESIDUAL] = std::max(
          {result_.primal_feasibility, result_.dual_feasibility, result_.complementarity});
      if (!converged || !lam_.allFinite()) return kNOT_CONVERGED;
    } else {
      svd_.compute(J_);
      const auto& sv = svd_.singularValues();
      info[kINFO_SINGULAR] = sv[sv.size() - 1];
      if (sv[sv.size() - 1] <= rank_tolerance_ * std::max(sv[0], 1e-300)) return kREDUNDANT;
      llt_G_.compute(G_);
      if (llt_G_.info() != Eigen::Success) return kREDUNDANT;
      lam_ = -g_;
      llt_G_.solveInPlace(lam_);
      u_.noalias() = G_ * lam_;
      info[kINFO_RESIDUAL] = (u_ + g_).lpNorm<Eigen::Infinity>();
    }
    u_.noalias() = J_ * vm;
    info[kINFO_IMPACT] = impact() ? 1.0 : 0.0;
    x_.noalias() = J_.transpose() * lam_;
    llt_M_.solveInPlace(x_);
    v1_ = v_free_ + x_;
  } else {
    v1_ = v_free_;
  }
  x_ = dt * v1_;
  pin::integrate(model_, qm, x_, q1_);
  q1_.segment<4>(3).normalize();  // the root quaternion, as the Python step's check
  if (!(v1_.allFinite() && q1_.allFinite())) return kNOT_FINITE;
  lam_all_.setZero();  // the warm start of the next step: this step's rows
  int row = 0;
  for (std::size_t a = 0; a < models_.size(); ++a) {
    const int size = models_[a].residualSize();
    lam_all_.segment(model_rows_[active_index_[a]], size) = lam_.segment(row, size);
    row += size;
  }
  return kOK;
}

int ConstrainedStep::step(In q, In v, In tau, double dt, Out q1, Out v1, Out impulse,
                          Out forces, OutBytes active, Out info) {
  const int nq = model_.nq, nv = model_.nv;
  UVMS_CHECK_ARGUMENT_SIZES(q.is({nq}) && v.is({nv}) && tau.is({nv}) && q1.is({nq}) &&
                            v1.is({nv}) && impulse.is({rows_max_}) && forces.is({force_size_}) &&
                            active.is({n_points()}) && info.is({kInfo}) && std::isfinite(dt) &&
                            dt > 0.0);
  std::lock_guard<std::mutex> lock(mutex_);
  std::fill(info.data, info.data + kInfo, 0.0);
  int status;
  try {
    status = run(q.data, v.data, tau.data, dt, info.data);
  } catch (const std::exception&) {  // an allocation failure: the Python step decides
    return kNOT_CONVERGED;
  }
  if (status != kOK) return status;
  std::memcpy(q1.data, q1_.data(), sizeof(double) * nq);
  std::memcpy(v1.data, v1_.data(), sizeof(double) * nv);
  std::fill(impulse.data, impulse.data + rows_max_, 0.0);
  if (rows_ > 0) std::memcpy(impulse.data, lam_.data(), sizeof(double) * rows_);
  write_forces(dt, forces.data);
  for (int k = 0; k < n_points(); ++k) active.data[k] = point_active_[k];
  return kOK;
}

// --------------------------------------------------------------------------- binding
namespace nb = nanobind;
using Doubles = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
using Ints = nb::ndarray<const std::int64_t, nb::c_contig, nb::device::cpu>;

template <typename T, typename Array>
ArrayView<const T> flat(const Array& a) {
  ArrayView<const T> out;
  out.data = a.data();
  out.ndim = 1;
  out.shape[0] = static_cast<std::ptrdiff_t>(a.size());
  return out;
}

void init_step(ConstrainedStep* self, Core& core, const Ints& kinds, const Ints& joints,
               const Doubles& frames, const Doubles& targets, const Doubles& planes,
               const Ints& point_start, const Doubles& points, const Doubles& settings) {
  new (self) ConstrainedStep(core, flat<std::int64_t>(kinds), flat<std::int64_t>(joints),
                             flat<double>(frames), flat<double>(targets), flat<double>(planes),
                             flat<std::int64_t>(point_start), flat<double>(points),
                             flat<double>(settings));
}

void bind_constrained_step(nb::module_& m) {
  nb::class_<ConstrainedStep> cls(m, "ConstrainedStep",
                                  "The compiled constrained step (constrained_step.hpp).");
  cls.def("__init__", &init_step, nb::arg("core"), nb::kw_only(), nb::arg("kinds"),
          nb::arg("joints"), nb::arg("frames"), nb::arg("targets"), nb::arg("planes"),
          nb::arg("point_start"), nb::arg("points"), nb::arg("settings"),
          nb::keep_alive<1, 2>(),
          "A step for bound constraints packed by uvms_pin/sim/compiled_constrained.py.");
  cls.def_prop_ro("rows_max", &ConstrainedStep::rows_max);
  cls.def_prop_ro("force_size", &ConstrainedStep::force_size);
  cls.def_prop_ro("n_points", &ConstrainedStep::n_points);
  m.attr("STEP_INFO") = static_cast<int>(kInfo);
  uvms_bindings::def_method(cls, "step", &ConstrainedStep::step,
                            "One constrained step: q1, v1, impulse, forces, active, info.");
}

}  // namespace uvms
