// One model's compiled core: the Pinocchio model, the fluid's constants per joint,
// and a pool of per-thread workspaces; single calls, batches and RK4 runs.
//
// Thread safety: the model and the constants are only read; every call takes a
// workspace from the pool (a mutex-guarded free list; a new one is made when all
// are in use) and gives it back, so calls from any number of threads at once are
// safe and give the serial results. Batches split their rows over `threads`
// std::threads, each with its own workspace.
#pragma once

#include <algorithm>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <pinocchio/multibody/joint/joints.hpp>

#include "stepper.hpp"

namespace uvms {

// Joint type codes, shared with uvms_pin/native/__init__.py (JOINT_CODES).
enum JointCode : int {
  kFreeFlyer = 0,
  kRX = 1, kRY = 2, kRZ = 3, kRevoluteUnaligned = 4,
  kPX = 5, kPY = 6, kPZ = 7, kPrismaticUnaligned = 8,
};

// The rigid model: per joint j >= 1 its parent, type code, axis (3, unaligned types),
// placement in the parent (12: rotation row-major, translation), lumped inertia (10:
// mass, center (3), rotational inertia about the center Ixx Ixy Ixz Iyy Iyz Izz);
// the armature (nv). Gravity is zero (the fluid's laws carry it, eq. 40.9).
inline Model build_model(int n_joints, const int* parents, const int* codes,
                              const double* axes, const double* placements,
                              const double* inertias, const double* armature, int nv_expected) {
  Model model;
  for (int j = 1; j < n_joints; ++j) {
    const int parent = parents[j];
    if (parent < 0 || parent >= j) throw std::invalid_argument("joint parents out of order");
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) R(r, s) = placements[12 * j + 3 * r + s];
    const Eigen::Vector3d p(placements[12 * j + 9], placements[12 * j + 10],
                            placements[12 * j + 11]);
    const pin::SE3 placement(R, p);
    const Eigen::Vector3d axis(axes[3 * j], axes[3 * j + 1], axes[3 * j + 2]);
    const std::string name = "joint_" + std::to_string(j);
    pin::JointIndex id;
    switch (codes[j]) {
      case kFreeFlyer: id = model.addJoint(parent, pin::JointModelFreeFlyer(), placement, name); break;
      case kRX: id = model.addJoint(parent, pin::JointModelRX(), placement, name); break;
      case kRY: id = model.addJoint(parent, pin::JointModelRY(), placement, name); break;
      case kRZ: id = model.addJoint(parent, pin::JointModelRZ(), placement, name); break;
      case kRevoluteUnaligned:
        id = model.addJoint(parent, pin::JointModelRevoluteUnaligned(axis), placement, name);
        break;
      case kPX: id = model.addJoint(parent, pin::JointModelPX(), placement, name); break;
      case kPY: id = model.addJoint(parent, pin::JointModelPY(), placement, name); break;
      case kPZ: id = model.addJoint(parent, pin::JointModelPZ(), placement, name); break;
      case kPrismaticUnaligned:
        id = model.addJoint(parent, pin::JointModelPrismaticUnaligned(axis), placement, name);
        break;
      default: throw std::invalid_argument("unknown joint code " + std::to_string(codes[j]));
    }
    const double* I = inertias + 10 * j;
    Eigen::Matrix3d Ic;
    Ic << I[4], I[5], I[6], I[5], I[7], I[8], I[6], I[8], I[9];
    model.appendBodyToJoint(id, pin::Inertia(I[0], Eigen::Vector3d(I[1], I[2], I[3]), Ic),
                            pin::SE3::Identity());
  }
  if (model.nv != nv_expected) throw std::invalid_argument("armature size differs from nv");
  if (model.njoints < 2 || model.joints[1].shortname() != "JointModelFreeFlyer")
    throw std::invalid_argument("the root joint must be a free flyer");
  for (int k = 0; k < model.nv; ++k) model.armature(k) = armature[k];
  model.gravity.setZero();
  return model;
}

class Core {
 public:
  using Alg = Algorithms<double>;
  using WS = Workspace<double>;

  Core(Model model, HydroModel<double> hm) : model_(std::move(model)), hm_(std::move(hm)) {}

  const Model& model() const { return model_; }
  const HydroModel<double>& hydro() const { return hm_; }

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

  int forward(const double* q, const double* v, const double* tau, double* a) {
    Lease ws(*this);
    return Alg::forward(model_, hm_, *ws, q, v, tau, a);
  }
  int inverse(const double* q, const double* v, const double* qdd, double* tau,
              double* Q = nullptr) {
    Lease ws(*this);
    return Alg::inverse(model_, hm_, *ws, q, v, qdd, tau, Q);
  }
  int hybrid(const double* q, const double* v, const double* a_joints, const double* thrust,
             double* a, double* tau) {
    Lease ws(*this);
    return Alg::hybrid(model_, hm_, *ws, q, v, a_joints, thrust, a, tau);
  }
  int mass_matrix(const double* q, double* M, bool rigid, bool added) {
    Lease ws(*this);
    return Alg::mass_matrix(model_, hm_, *ws, q, M, rigid, added);
  }
  // h(q, v): the RNEA at zero acceleration.
  int bias(const double* q, const double* v, double* h) {
    Lease ws(*this);
    return Alg::inverse(model_, hm_, *ws, q, v, (*ws).zeros.data(), h);
  }
  int integrate(const double* q, const double* dv, double* out) {
    Eigen::Map<Eigen::VectorXd> o(out, model_.nq);
    pin::integrate(model_, Eigen::Map<const Eigen::VectorXd>(q, model_.nq),
                   Eigen::Map<const Eigen::VectorXd>(dv, model_.nv), o);
    return kOk;
  }
  int rk4_run(double* q, double* v, long step0, double h, long n_steps, const double* tau,
              const double* thrust, const JointMotion& motion, double max_speed, long& done,
              const JointLimits& limits = JointLimits()) {
    Lease ws(*this);
    Stepper stepper(model_, hm_, *ws, motion, tau, thrust);
    stepper.limits = limits;
    return stepper.run(q, v, step0, h, n_steps, max_speed, done);
  }

  int joint_limit_stop(double* q, double* v, const double* lower, const double* upper,
                       std::int8_t* events) {
    Lease ws(*this);
    const JointMotion none;
    Stepper stepper(model_, hm_, *ws, none, nullptr, nullptr);
    stepper.limits.lower = lower;
    stepper.limits.upper = upper;
    stepper.limits.mode = JointLimits::kStop;
    return stepper.stop_at_limits(q, v, events);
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
