// A Core's model and fluid constants rebuilt from the packed arrays of
// uvms_pin/native/packing.py, read by the field names of layout.hpp. Sizes are
// checked first; a wrong one throws std::invalid_argument (a ValueError in Python:
// an internal inconsistency, the packing and this reader disagree).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include <pinocchio/multibody/joint/joints.hpp>
#include <pinocchio/multibody/model.hpp>

#include "array_view.hpp"
#include "hydro_model.hpp"
#include "joint_collection.hpp"
#include "layout.hpp"

namespace uvms {

namespace pin = pinocchio;

// The rigid model: per joint j >= 1 its parent, type (JointType), axis (3, unaligned
// types), placement in the parent and lumped inertia (layout::placement, ::inertia);
// the armature (nv). Gravity is zero (the fluid's laws carry it, eq. 40.9).
struct ModelArrays {
  InInts parents, joint_types;
  In axes, placements, inertias, armature;
};

// The fluid: which terms are on, the current in W [m/s] (3), per joint a
// layout::joint_fluid row and the starts of its strips and lines, the strip and line
// rows (joint by joint), and the damping laws (their joints and layout::damping rows).
struct FluidArrays {
  Flags flags;
  In current_W, joint_fluid;
  InInts strip_start;
  In strips;
  InInts line_start;
  In lines;
  InInts damping_joint;
  In damping;
};

inline void need(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("internal: compiled core arrays: " + what);
}

template <int Rows, int Cols, typename Matrix>
inline void read_matrix(const double* row, Matrix& out) {  // row-major
  for (int r = 0; r < Rows; ++r)
    for (int c = 0; c < Cols; ++c) out(r, c) = row[Cols * r + c];
}

inline pin::SE3 read_placement(const double* rotation, const double* translation) {
  Eigen::Matrix3d R;
  read_matrix<3, 3>(rotation, R);
  return pin::SE3(R, Eigen::Vector3d(translation[0], translation[1], translation[2]));
}

inline Model build_model(const ModelArrays& a) {
  namespace P = layout::placement;
  namespace I = layout::inertia;
  const std::ptrdiff_t nj = a.parents.size();
  need(nj >= 2 && a.joint_types.size() == nj && a.axes.size() == 3 * nj &&
           a.placements.size() == P::kWidth * nj && a.inertias.size() == I::kWidth * nj,
       "model sizes");
  Model model;
  for (std::ptrdiff_t j = 1; j < nj; ++j) {
    const auto parent = static_cast<pin::JointIndex>(a.parents.data[j]);
    if (a.parents.data[j] < 0 || a.parents.data[j] >= j)
      throw std::invalid_argument("joint parents out of order");
    const double* X = a.placements.data + P::kWidth * j;
    const pin::SE3 placement = read_placement(X + P::at(P::rotation), X + P::at(P::translation));
    const Eigen::Vector3d axis(a.axes.data[3 * j], a.axes.data[3 * j + 1], a.axes.data[3 * j + 2]);
    const std::string name = "joint_" + std::to_string(j);
    pin::JointIndex id;
    switch (a.joint_types.data[j]) {
#define UVMS_ADD_ALIGNED(type) \
  case k##type: id = model.addJoint(parent, pin::type(), placement, name); break;
      UVMS_ADD_ALIGNED(JointModelFreeFlyer)
      UVMS_ADD_ALIGNED(JointModelRX)
      UVMS_ADD_ALIGNED(JointModelRY)
      UVMS_ADD_ALIGNED(JointModelRZ)
      UVMS_ADD_ALIGNED(JointModelPX)
      UVMS_ADD_ALIGNED(JointModelPY)
      UVMS_ADD_ALIGNED(JointModelPZ)
#undef UVMS_ADD_ALIGNED
      case kJointModelRevoluteUnaligned:
        id = model.addJoint(parent, pin::JointModelRevoluteUnaligned(axis), placement, name);
        break;
      case kJointModelPrismaticUnaligned:
        id = model.addJoint(parent, pin::JointModelPrismaticUnaligned(axis), placement, name);
        break;
      default:
        throw std::invalid_argument("unknown joint type " + std::to_string(a.joint_types.data[j]));
    }
    const double* row = a.inertias.data + I::kWidth * j;
    const double* c = row + I::at(I::lever);
    const double* r = row + I::at(I::rotational);  // Ixx Ixy Ixz Iyy Iyz Izz
    Eigen::Matrix3d Ic;
    Ic << r[0], r[1], r[2], r[1], r[3], r[4], r[2], r[4], r[5];
    model.appendBodyToJoint(id, pin::Inertia(row[I::at(I::mass)], Eigen::Vector3d(c[0], c[1], c[2]), Ic),
                            pin::SE3::Identity());
  }
  need(a.armature.size() == model.nv, "armature size differs from nv");
  if (model.joints[1].shortname() != "JointModelFreeFlyer")
    throw std::invalid_argument("the root joint must be a free flyer");
  for (int k = 0; k < model.nv; ++k) model.armature(k) = a.armature.data[k];
  model.gravity.setZero();
  return model;
}

// The rows [start[j], start[j + 1]) of each joint: starts from 0, sorted, to n_rows.
inline void check_starts(const InInts& start, std::ptrdiff_t nj, std::ptrdiff_t n_rows,
                         const char* what) {
  need(start.size() == nj + 1 && start.data[0] == 0 && start.data[nj] == n_rows, what);
  for (std::ptrdiff_t j = 0; j < nj; ++j)
    need(start.data[j] <= start.data[j + 1], "starts not sorted");
}

inline HydroModel<double> build_hydro(const Model& model, const FluidArrays& a) {
  namespace F = layout::joint_fluid;
  namespace S = layout::strip;
  namespace L = layout::line;
  namespace D = layout::damping;
  const std::ptrdiff_t nj = model.njoints;
  const std::ptrdiff_t n_strips = a.strips.size() / S::kWidth, n_lines = a.lines.size() / L::kWidth;
  need(a.current_W.size() == 3 && a.joint_fluid.size() == F::kWidth * nj, "per-joint sizes");
  need(a.strips.size() == S::kWidth * n_strips && a.lines.size() == L::kWidth * n_lines,
       "strip/line rows");
  check_starts(a.strip_start, nj, n_strips, "strip starts");
  check_starts(a.line_start, nj, n_lines, "line starts");
  const std::ptrdiff_t nd = a.damping_joint.size();
  need(a.damping.size() == D::kWidth * nd, "damping sizes");
  HydroModel<double> hm;
  hm.flags = a.flags;
  hm.current_W = Eigen::Vector3d(a.current_W.data[0], a.current_W.data[1], a.current_W.data[2]);
  hm.has_current = !hm.current_W.isZero(0.0);
  hm.joints.resize(static_cast<std::size_t>(nj));
  for (std::ptrdiff_t j = 0; j < nj; ++j) {
    const double* row = a.joint_fluid.data + F::kWidth * j;
    auto& jh = hm.joints[static_cast<std::size_t>(j)];
    read_matrix<6, 6>(row + F::at(F::added_mass), jh.added_mass);
    jh.has_added_mass = !jh.added_mass.isZero(0.0);
    jh.buoyancy = row[F::at(F::buoyancy)];
    jh.weight = row[F::at(F::weight)];
    jh.buoyancy_moment = Eigen::Map<const Eigen::Vector3d>(row + F::at(F::buoyancy_moment));
    jh.weight_moment = Eigen::Map<const Eigen::Vector3d>(row + F::at(F::weight_moment));
    jh.strip_begin = static_cast<int>(a.strip_start.data[j]);
    jh.strip_end = static_cast<int>(a.strip_start.data[j + 1]);
    jh.line_begin = static_cast<int>(a.line_start.data[j]);
    jh.line_end = static_cast<int>(a.line_start.data[j + 1]);
  }
  auto& s = hm.strips;
  for (std::ptrdiff_t k = 0; k < n_strips; ++k) {
    const double* r = a.strips.data + S::kWidth * k;
    const double *p = r + S::at(S::point), *e = r + S::at(S::direction),
                 *m = r + S::at(S::moment_arm);
    s.rx.push_back(p[0]); s.ry.push_back(p[1]); s.rz.push_back(p[2]);
    s.ex.push_back(e[0]); s.ey.push_back(e[1]); s.ez.push_back(e[2]);
    s.mx.push_back(m[0]); s.my.push_back(m[1]); s.mz.push_back(m[2]);
    s.alpha.push_back(r[S::at(S::alpha)]);
    s.beta.push_back(r[S::at(S::beta)]);
    s.coef.push_back(r[S::at(S::coef)]);
    s.scale.push_back(r[S::at(S::scale)]);
  }
  for (std::ptrdiff_t k = 0; k < n_lines; ++k) {
    const double* r = a.lines.data + L::kWidth * k;
    Line<double> l;
    l.n = Eigen::Map<const Eigen::Vector3d>(r + L::at(L::normal));
    l.cn = Eigen::Map<const Eigen::Vector3d>(r + L::at(L::center_cross_normal));
    l.an = Eigen::Map<const Eigen::Vector3d>(r + L::at(L::axis_cross_normal));
    l.cn_moment = Eigen::Map<const Eigen::Vector3d>(r + L::at(L::moment_center));
    l.h = r[L::at(L::half_length)];
    l.k = r[L::at(L::coef)];
    l.scale = r[L::at(L::scale)];
    hm.lines.push_back(l);
  }
  for (std::ptrdiff_t k = 0; k < nd; ++k) {
    const std::int64_t j = a.damping_joint.data[k];
    need(j >= 1 && j < nj, "damping joint");
    const double* r = a.damping.data + D::kWidth * k;
    DampingLaw<double> d;
    d.jMl = read_placement(r + D::at(D::rotation), r + D::at(D::translation));
    d.identity = d.jMl.rotation() == Eigen::Matrix3d::Identity() && d.jMl.translation().isZero(0.0);
    read_matrix<6, 6>(r + D::at(D::linear), d.linear);
    read_matrix<6, 6>(r + D::at(D::quadratic), d.quadratic);
    read_matrix<6, 6>(r + D::at(D::forward), d.forward);
    hm.joints[static_cast<std::size_t>(j)].damping.push_back(d);
  }
  return hm;
}

}  // namespace uvms
