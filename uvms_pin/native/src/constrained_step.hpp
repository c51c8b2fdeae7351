// The constrained step of uvms_pin/sim/constrained.py (its Python ConstrainedStepper is
// the specification), compiled: one velocity-level Moreau-Euler step of dt from (q, v)
// under a held tau, with the impulse of the constraint rows solved by Pinocchio's own
// constraint machinery (its constraint models, Jacobian and Delassus operator, its
// ADMM with the Coulomb cones):
//
//   v_free = v + dt M^-1 (tau - h)                 (M with the added mass, h every term)
//   G = J M^-1 J^T,  g = J v_free + sqrt(kp) e     (J, e from Pinocchio's models at q)
//   Lambda: G Lambda = -g (bilateral rows only, Cholesky, after the rank check of J)
//           or pin::ADMMConstraintSolver (a contact: Lambda in the cones)
//   v1 = v_free + M^-1 J^T Lambda,  q1 = q (+) dt v1
//
// The constraint models are built once, at construction: a weld a FrameAnchor model, an
// anchor a PointAnchor model, every point of a plane contact a PointContact model with
// its Coulomb cone; a contact point is active in a step when its gap at the step's start
// is <= its margin (its model's plane point is then the point's projection on the
// plane). The active list is rebuilt only when the active set changes; the matrices are
// resized only then: at a constant active set this code allocates nothing per step, but
// Pinocchio 4.0's ADMM does, a few small blocks per solve (its dual-cone projection
// visitor, the Lanczos spectrum, DelassusOperatorDense::rebuild's block-diagonal damping).
//
// Warm start (on request): the ADMM starts from the last step's impulse of the same
// rows (zero for a point newly active) and must reach kWarmTolerance times the
// tolerance; when it does not, the step is solved cold, from zero, to the tolerance (the
// Python step's solve). The tighter bound matters: Pinocchio's ADMM accepts its start
// when the residuals there are below the tolerance (0 iterations), and a start just
// below 1e-6 m/s, step after step at rest, keeps the rows' velocity residual of one sign:
// the skids creep up by their margin and lift off. Held to 1e-8, the rest stays
// (uvms_pin/sim/compiled_constrained.py, "Warm start").
//
// Never an exception out of step(): a status code (codes.hpp); kNOT_CONVERGED,
// kREDUNDANT and kNOT_FINITE are the solver's, with the numbers of the Python errors in
// info. Thread safety: one workspace per ConstrainedStep, guarded by its mutex.
#pragma once

#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>

#include "array_view.hpp"
#include "core.hpp"

// GCC 12 rejects the static_assert(false) of an unused primary template in Pinocchio's
// pinocchio/src/constraints/utils.hxx (ComputeBlockDiagonalPatternImpl; GCC >= 13
// accepts it, P2593), which Pinocchio skips under its own guard for GCC < 12: GCC 12
// is taken through the same guard (the headers' other __GNUC__ tests are >= 4 or 7).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#define UVMS_GCC12_STATIC_ASSERT_GUARD
#pragma push_macro("__GNUC__")
#undef __GNUC__
#define __GNUC__ 11
#endif
#include <pinocchio/algorithm/delassus-operator.hpp>
#include <pinocchio/algorithm/solvers/admm-solver.hpp>
#include <pinocchio/constraints.hpp>
#ifdef UVMS_GCC12_STATIC_ASSERT_GUARD
#pragma pop_macro("__GNUC__")
#undef UVMS_GCC12_STATIC_ASSERT_GUARD
#endif

namespace uvms {

// The kinds of bound constraints (uvms_pin/sim/compiled_constrained.py packs them).
enum ConstraintKind : int { kWELD = 0, kANCHOR = 1, kCONTACT = 2 };

// A warm-started ADMM solves to this fraction of the tolerance (the module comment).
inline constexpr double kWarmTolerance = 0.01;

// The fields of a step's info (kInfo doubles).
enum StepInfo : int {
  kINFO_ROWS = 0,        // rows of the step
  kINFO_ITERATIONS = 1,  // the ADMM's iterations (0: exact)
  kINFO_RESIDUAL = 2,    // the solver's largest residual
  kINFO_IMPACT = 3,      // 1 when a row's velocity error at the start exceeds the tolerance
  kINFO_SINGULAR = 4,    // the smallest singular value of J (bilateral rows only)
  kINFO_ADMM = 5,        // 1 when solved by the ADMM
  kInfo = 6
};

class ConstrainedStep {
 public:
  using CModel = pin::ConstraintModel;
  using CData = pin::ConstraintData;
  using MatrixX = Eigen::MatrixXd;
  using VectorX = Eigen::VectorXd;

  // The bound constraints, in order (n of them): kinds (n) ConstraintKind, joints (n) the
  // frame's parent joint, frames (n, 12) its placement in the joint, targets (n, 12) a
  // weld's target placement oMc1 (an anchor's anchor point in its translation), planes
  // (n, 15) a contact's normal (3), offset, mu, margin and its contact frame (9), the
  // points (P, 3) in the frames (an anchor's point; a contact's points; point_start
  // (n + 1)), and settings (kp, tolerance, max_iterations, rank_tolerance,
  // impact_tolerance, warm_start: 1 to start the ADMM from the last step's impulse).
  // Placements: the rotation's 9 entries row-major, then the translation. Sizes are the packer's: a wrong one throws std::invalid_argument.
  ConstrainedStep(Core& core, InInts kinds, InInts joints, In frames, In targets, In planes,
                  InInts point_start, In points, In settings);

  int rows_max() const { return rows_max_; }
  int force_size() const { return force_size_; }
  int n_points() const { return static_cast<int>(point_active_.size()); }

  // One step of dt from (q, v) under tau into q1 (nq), v1 (nv), the impulse (rows_max,
  // the step's rows first, Pinocchio's order), the forces Lambda / dt per constraint
  // (force_size: a weld's LOCAL wrench (6), an anchor's world force (3), a contact's
  // world force per point (3 n), zero where inactive), active (n_points) and info
  // (kInfo). q1, v1 may be q, v. A status code (codes.hpp).
  int step(In q, In v, In tau, double dt, Out q1, Out v1, Out impulse, Out forces,
           OutBytes active, Out info);

 private:
  struct Spec {
    int kind, joint, first_model, n_models, first_point, n_points, first_row, force_offset;
    pin::SE3 frame, target;
    Eigen::Vector3d normal;
    Eigen::Matrix3d rotation;
    double offset, mu, margin;
  };

  int run(const double* q, const double* v, const double* tau, double dt, double* info);
  void activate();  // the active models and their rows for this step's gaps
  void write_forces(double dt, double* forces) const;
  bool solve_admm(bool warm);  // the ADMM into lam_: converged and finite
  bool impact() const;

  const Model& model_;
  const HydroModel<double>& hm_;
  Workspace<double> ws_;
  std::mutex mutex_;
  std::vector<Spec> specs_;
  std::vector<Eigen::Vector3d> points_;  // per point, in its frame
  std::vector<double> gaps_;             // per point, at the step's start
  std::vector<std::int8_t> point_active_, last_active_;
  std::vector<CModel> all_models_, models_;  // every model / this step's active ones
  std::vector<CData> datas_;
  std::vector<int> active_index_;  // per active model, its index in all_models_
  std::vector<std::int8_t> active_contact_;  // per active model, 1 for a contact point
  std::vector<int> model_rows_;    // per model of all_models_, its first row in lam_all_
  int rows_max_ = 0, force_size_ = 0, rows_ = 0;
  bool unilateral_ = false, have_pattern_ = false, warm_start_ = false;
  double kp_, tolerance_, rank_tolerance_, impact_tolerance_;
  int max_iterations_;
  // the step's arrays (sized at construction, or when the active set changes)
  MatrixX M_, J_, MinvJT_, G_;
  VectorX h_, x_, v_free_, v1_, q1_, e_, g_, lam_, lam_all_, guess_, u_, zeros_;
  Eigen::LLT<MatrixX> llt_M_, llt_G_;
  Eigen::JacobiSVD<MatrixX> svd_;
  pin::DelassusOperatorDense delassus_;
  pin::ADMMConstraintSolver solver_;
  pin::ADMMSolverSettings admm_settings_;
  pin::ADMMSolverResult result_;
};

}  // namespace uvms
