// The compiled rigid-body core of uvms-pin: Pinocchio's algorithms behind a C ABI.
//
// Python (uvms_pin/native/__init__.py) rebuilds here, from arrays, the same
// floating-base pinocchio::Model it built from the URDF (joint types, axes, joint
// placements, lumped inertias, armature; gravity zero) and calls these functions;
// the numba kernel (uvms_pin/dynamics/kernel.py) calls them too, from compiled
// loops, with no Python in between. Nothing here knows about hydrodynamics: this
// file only exposes crba + nonLinearEffects, rnea + computeJointJacobians, the sparse
// Cholesky of the mass matrix, integrate and the SE(3) tangent map, with their
// outputs copied into caller-owned row-major arrays.
//
// Pinocchio is used header-only (the headers of the `pin` wheel), so this library
// does not link against the wheel's libpinocchio and does not depend on its ABI.

#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <string>

#include <pinocchio/multibody.hpp>
#include <pinocchio/spatial.hpp>
#include <pinocchio/algorithm/cholesky.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea.hpp>

namespace {

namespace pin = pinocchio;

struct Core {
  pin::Model model;
  pin::Data data;
  explicit Core(const pin::Model& m) : model(m), data(m) {}
};

// Joint type codes, shared with uvms_pin/native/__init__.py (JOINT_CODES).
enum JointCode : int {
  kFreeFlyer = 0,
  kRX = 1, kRY = 2, kRZ = 3, kRevoluteUnaligned = 4,
  kPX = 5, kPY = 6, kPZ = 7, kPrismaticUnaligned = 8,
};

// Copy the world-frame Jacobian and the joint placements into row-major arrays.
void copy_kinematics(const Core& c, double* J, double* R, double* p) {
  const pin::Model& m = c.model;
  const pin::Data& d = c.data;
  const int nv = m.nv;
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < nv; ++k) J[r * nv + k] = d.J(r, k);
  for (int j = 0; j < m.njoints; ++j) {
    const auto& X = d.oMi[j];
    for (int r = 0; r < 3; ++r) {
      for (int s = 0; s < 3; ++s) R[9 * j + 3 * r + s] = X.rotation()(r, s);
      p[3 * j + r] = X.translation()(r);
    }
  }
}

// Copy one spatial motion per joint (data.a or data.a_gf) into a row-major array.
template <typename MotionVector>
void copy_motions(const Core& c, const MotionVector& motions, double* out) {
  for (int j = 0; j < c.model.njoints; ++j) {
    const auto v = motions[j].toVector();
    for (int r = 0; r < 6; ++r) out[6 * j + r] = v(r);
  }
}

}  // namespace

extern "C" {

// The version of this C interface; uvms_pin/native/__init__.py refuses a library
// whose version differs from its own ABI_VERSION.
int uvms_core_abi(void) { return 1; }

// A new core, or null if the description is invalid (a parent index out of order or
// an unknown joint code). Per joint j (index 0, the universe, is skipped): its
// parent, type code, axis (3, for the unaligned types), placement in the parent
// (12: rotation row-major, translation) and lumped inertia (10: mass, center (3),
// rotational inertia about the center Ixx Ixy Ixz Iyy Iyz Izz); then the armature
// (nv) and the gravity (3). Inertias are not checked here: the Python side passes
// the arrays of a model Pinocchio already accepted.
void* uvms_core_new(int n_joints, const int* parents, const int* codes, const double* axes,
                    const double* placements, const double* inertias, const double* armature,
                    const double* gravity) {
  try {
    pin::Model model;
    for (int j = 1; j < n_joints; ++j) {
      const int parent = parents[j];
      if (parent < 0 || parent >= j) return nullptr;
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
        default: return nullptr;
      }
      const double* I = inertias + 10 * j;  // m, c (3), Ixx Ixy Ixz Iyy Iyz Izz about c
      Eigen::Matrix3d Ic;
      Ic << I[4], I[5], I[6], I[5], I[7], I[8], I[6], I[8], I[9];
      model.appendBodyToJoint(id, pin::Inertia(I[0], Eigen::Vector3d(I[1], I[2], I[3]), Ic),
                              pin::SE3::Identity());
    }
    for (int k = 0; k < model.nv; ++k) model.armature(k) = armature[k];
    model.gravity = pin::Motion(Eigen::Vector3d(gravity[0], gravity[1], gravity[2]),
                                Eigen::Vector3d::Zero());
    return new Core(model);
  } catch (...) {
    return nullptr;
  }
}

void uvms_core_free(void* core) { delete static_cast<Core*>(core); }

int uvms_core_nq(const void* core) { return static_cast<const Core*>(core)->model.nq; }
int uvms_core_nv(const void* core) { return static_cast<const Core*>(core)->model.nv; }
int uvms_core_njoints(const void* core) {
  return static_cast<const Core*>(core)->model.njoints;
}

// crba (WORLD convention: also the placements and the world-frame Jacobian) and
// nonLinearEffects: M (upper triangle), nle = C v + g, J, R, p and data.a_gf
// (LOCAL J_dot v - gravity) in a_gf.
void uvms_core_crba_nle(void* core, const double* q, const double* v, double* M, double* nle,
                        double* J, double* R, double* p, double* a_gf) {
  Core& c = *static_cast<Core*>(core);
  const int nq = c.model.nq, nv = c.model.nv;
  const Eigen::Map<const Eigen::VectorXd> qm(q, nq);
  pin::crba(c.model, c.data, qm, pin::Convention::WORLD);
  pin::nonLinearEffects(c.model, c.data, qm, Eigen::Map<const Eigen::VectorXd>(v, nv));
  for (int r = 0; r < nv; ++r) {
    nle[r] = c.data.nle(r);
    for (int s = r; s < nv; ++s) M[r * nv + s] = c.data.M(r, s);
  }
  copy_kinematics(c, J, R, p);
  copy_motions(c, c.data.a_gf, a_gf);
}

// computeJointJacobians + rnea: tau_rigid = M_RB a + C v + g, J, R, p as above and
// data.a_gf (LOCAL J a + J_dot v - gravity) in a_gf.
void uvms_core_inverse(void* core, const double* q, const double* v, const double* a,
                       double* tau, double* J, double* R, double* p, double* a_gf) {
  Core& c = *static_cast<Core*>(core);
  const int nq = c.model.nq, nv = c.model.nv;
  const Eigen::Map<const Eigen::VectorXd> qm(q, nq);
  pin::computeJointJacobians(c.model, c.data, qm);
  pin::rnea(c.model, c.data, qm, Eigen::Map<const Eigen::VectorXd>(v, nv),
            Eigen::Map<const Eigen::VectorXd>(a, nv));
  for (int r = 0; r < nv; ++r) tau[r] = c.data.tau(r);
  copy_kinematics(c, J, R, p);
  copy_motions(c, c.data.a_gf, a_gf);
}

// x = M^-1 rhs by Pinocchio's sparse Cholesky; M is full (row-major, symmetric) and
// must have the sparsity of the model's mass matrix. Returns 1 when a pivot is not
// positive (M not positive-definite), else 0.
int uvms_core_solve(void* core, const double* M, const double* rhs, double* x) {
  Core& c = *static_cast<Core*>(core);
  const int nv = c.model.nv;
  for (int r = 0; r < nv; ++r)
    for (int s = r; s < nv; ++s) c.data.M(r, s) = M[r * nv + s];
  pin::cholesky::decompose(c.model, c.data);
  for (int k = 0; k < nv; ++k)
    if (!(c.data.D(k) > 0.0)) return 1;
  Eigen::Map<Eigen::VectorXd> xm(x, nv);
  xm = Eigen::Map<const Eigen::VectorXd>(rhs, nv);
  pin::cholesky::solve(c.model, c.data, xm);
  return 0;
}

// q_out = q (+) dv (Pinocchio's integrate).
void uvms_core_integrate(void* core, const double* q, const double* dv, double* q_out) {
  Core& c = *static_cast<Core*>(core);
  Eigen::Map<Eigen::VectorXd> out(q_out, c.model.nq);
  pin::integrate(c.model, Eigen::Map<const Eigen::VectorXd>(q, c.model.nq),
                 Eigen::Map<const Eigen::VectorXd>(dv, c.model.nv), out);
}

// out = Jlog6(exp6(theta)) v: the free-flyer block of the RKMK tangent map
// (uvms_pin/sim/integrators.py); theta, v, out have 6 entries.
void uvms_core_tangent6(const double* theta, const double* v, double* out) {
  const pin::SE3 X = pin::exp6(pin::Motion(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(theta)));
  Eigen::Matrix<double, 6, 6> Jl;
  pin::Jlog6(X, Jl);
  Eigen::Map<Eigen::Matrix<double, 6, 1>> result(out);
  result.noalias() = Jl * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(v);
}

}  // extern "C"

// A Python extension module with no functions: importing it locates the library
// (uvms_pin/native/__init__.py then opens it with ctypes and llvmlite).
static struct PyModuleDef core_module = {
    PyModuleDef_HEAD_INIT, "_core",
    "uvms-pin's compiled rigid-body core; its C functions are called through ctypes and numba.",
    -1, nullptr};

PyMODINIT_FUNC PyInit__core(void) { return PyModule_Create(&core_module); }
