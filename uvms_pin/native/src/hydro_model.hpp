// The constants of the hydrodynamic laws, per joint of the Pinocchio model.
//
// Built once per model by core_build.hpp from the rows uvms_pin/native/packing.py packs
// (from uvms_pin.dynamics.body_arrays.BodyArrays, which come from the URDF's
// <hydrodynamics> blocks through uvms_pin.model.BodyTable). Every law is a body
// wrench that depends on the pose and the twist only, so the bodies (links) lumped
// on one joint are folded into that joint's frame J there, where the recursions
// (recursions.hpp) use them:
//  * added mass, eq. 40.2: M_A,J = X_LJ^T M_A,L X_LJ summed over the joint's links
//    (a general symmetric 6x6 inertia, constant in J);
//  * buoyancy and gravity, eq. 40.9: the sums rho g V, rho g V c_B (in J) and
//    m g, m g c_G, whose wrenches along the world's vertical are exact sums of the
//    per-link wrenches (parallel forces);
//  * strip drag, eqs. 40.3-40.8: each strip's point and direction mapped into J
//    (the strip law is invariant under a rigid change of frame);
//  * the closed-form lines of hydrodynamics/line_drag.py: n, c x n, a x n in J;
//  * the damping law (hydrodynamics/damping.py) is not frame invariant (|nu| nu is
//    taken component-wise in the link axes): it stays in the link frame, with the
//    link's placement in J.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <pinocchio/spatial/se3.hpp>

namespace uvms {

template <typename Scalar>
struct Types {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  using Mat6 = Eigen::Matrix<Scalar, 6, 6>;
  using Mat63 = Eigen::Matrix<Scalar, 6, 3>;
  using SE3 = pinocchio::SE3Tpl<Scalar, 0>;
};

// Which terms are on (uvms_pin.dynamics.options.HydroOptions).
struct Flags {
  bool added_mass = false, drag = false, buoyancy = false, gravity = false;
};

// A damping law of one link, kept in the link frame L.
template <typename Scalar>
struct DampingLaw {
  using T = Types<Scalar>;
  typename T::SE3 jMl;         // link frame in the joint frame
  bool identity = true;        // jMl is the identity: no transform needed
  typename T::Mat6 linear;     // D_L [N s/m, ...]
  typename T::Mat6 quadratic;  // Q of D_Q[i, j] = Q[i, j] |nu_j|
  typename T::Mat6 forward;    // D_LFS, multiplied by the signed surge u_r
};

// A closed-form two-axis line in the joint frame (hydrodynamics/line_drag.py).
template <typename Scalar>
struct Line {
  using T = Types<Scalar>;
  typename T::Vec3 n, cn, an;  // normal, c x n, a x n [m]
  typename T::Vec3 cn_moment;  // c x n + (s - 1) p x n: the moment's (native/packing.py)
  Scalar h, k, scale;          // half-length [m], 1/2 rho C_D b [kg/m^2], force factor
};

// Per joint (index 0, the universe, is unused).
template <typename Scalar>
struct JointHydro {
  using T = Types<Scalar>;
  bool has_added_mass = false;
  typename T::Mat6 added_mass;  // M_A,J [kg, kg m, kg m^2]
  Scalar buoyancy = 0;          // rho g V [N]
  typename T::Vec3 buoyancy_moment = T::Vec3::Zero();  // rho g V c_B [N m]
  Scalar weight = 0;            // g m [N]
  typename T::Vec3 weight_moment = T::Vec3::Zero();    // g m c_G [N m]
  int strip_begin = 0, strip_end = 0;
  int line_begin = 0, line_end = 0;
  std::vector<DampingLaw<Scalar>> damping;
};

// Strips of all joints, structure of arrays (joint by joint), in their joint frames:
// point r, direction e, moment arm m = r + (s - 1) p (uvms_pin/native/packing.py).
template <typename Scalar>
struct Strips {
  std::vector<Scalar> rx, ry, rz, ex, ey, ez, mx, my, mz, alpha, beta, coef, scale;
  int size() const { return static_cast<int>(alpha.size()); }
};

template <typename Scalar>
struct HydroModel {
  using T = Types<Scalar>;
  Flags flags;
  typename T::Vec3 current_W = T::Vec3::Zero();  // v_c [m/s], zero when off
  bool has_current = false;
  std::vector<JointHydro<Scalar>> joints;
  Strips<Scalar> strips;
  std::vector<Line<Scalar>> lines;
};

}  // namespace uvms
