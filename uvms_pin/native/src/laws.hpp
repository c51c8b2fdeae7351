// The hydrodynamic laws as body wrenches in a joint frame J, templated on the scalar.
//
// The numpy reference of every law is in hydrodynamics/ (the specification); these
// are the same formulas, evaluated on the constants of hydro_model.hpp, and are
// checked against the reference term by term (tests/dynamics/test_kernel.py). All
// twists and wrenches are [linear; angular] (Pinocchio's order), in J, about J's
// origin. "Applied" wrenches act on the body (the paper's F_r sign).
#pragma once

#include <algorithm>
#include <cmath>

#include <pinocchio/spatial/force.hpp>
#include <pinocchio/spatial/motion.hpp>

#include "hydro_model.hpp"

namespace uvms {

// (K0, K1) = (int |u| u ds, int s |u| u ds) for u = alpha + beta s on [-h, h]
// (hydrodynamics/line_drag.py, signed_square_moments): exact, each side of the root
// of u expanded about its midpoint so that no large terms cancel.
template <typename Scalar>
inline void signed_square_moments(const Scalar& alpha, const Scalar& beta, const Scalar& h,
                                  Scalar& K0, Scalar& K1) {
  using std::abs;
  auto squares = [&](const Scalar& lo, const Scalar& hi, Scalar& i0, Scalar& i1) {
    const Scalar m = Scalar(0.5) * (lo + hi);
    const Scalar d = Scalar(0.5) * (hi - lo);
    const Scalar um = alpha + beta * m;
    const Scalar d3 = d * d * d;
    i0 = Scalar(2) * d * um * um + (Scalar(2) / Scalar(3)) * beta * beta * d3;
    i1 = m * i0 + (Scalar(4) / Scalar(3)) * um * beta * d3;
  };
  if (abs(alpha) >= abs(beta) * h) {  // u keeps the sign of alpha on the whole segment
    Scalar i0, i1;
    squares(-h, h, i0, i1);
    if (alpha > Scalar(0)) {
      K0 = i0;
      K1 = i1;
    } else if (alpha < Scalar(0)) {
      K0 = -i0;
      K1 = -i1;
    } else {
      K0 = Scalar(0);
      K1 = Scalar(0);
    }
    return;
  }
  const Scalar root = -alpha / beta;  // strictly inside (-h, h)
  Scalar l0, l1, r0, r1;
  squares(-h, root, l0, l1);
  squares(root, h, r0, r1);
  if (beta > Scalar(0)) {
    K0 = r0 - l0;
    K1 = r1 - l1;
  } else {
    K0 = l0 - r0;
    K1 = l1 - r1;
  }
}

// Added-mass velocity terms, eq. 40.2 with a current fixed in W:
//   b_A = M_A [w x c_J; 0] + nu_r x* (M_A nu_r),
// so that the applied added-mass wrench is F_A = -(M_A a + b_A), with a the joint
// frame's spatial acceleration (d/dt nu_r = a + [w x c_J; 0] for the relative twist
// nu_r = nu - [c_J; 0], c_J = R_WJ^T v_c).
template <typename Scalar>
inline typename Types<Scalar>::Vec6 added_mass_bias(const typename Types<Scalar>::Mat6& MA,
                                                    const typename Types<Scalar>::Vec6& nu_r,
                                                    const typename Types<Scalar>::Vec3& c_J) {
  using T = Types<Scalar>;
  const auto w = nu_r.template tail<3>();
  const auto vr = nu_r.template head<3>();
  typename T::Vec6 out = MA.template leftCols<3>() * w.cross(c_J);  // M_A [w x c_J; 0]
  const typename T::Vec6 mom = MA * nu_r;
  out.template head<3>() += w.cross(mom.template head<3>());
  out.template tail<3>() += vr.cross(mom.template head<3>()) + w.cross(mom.template tail<3>());
  return out;
}

// Drag of the strips of one joint, eqs. 40.3-40.8: on strip k at r with axis e,
// U = -(v_r + w x r), the force sc * k |o| o with o = alpha U + beta (U . e) e, and
// the moment m x (k |o| o) about J's origin, m the strip's moment arm (hydrodynamics/
// drag.py scales the force by sc but not the moment about the link origin).
// Accumulated into f (applied, J frame).
template <typename Scalar>
inline void add_strip_drag(const Strips<Scalar>& s, int begin, int end,
                           const typename Types<Scalar>::Vec6& nu_r,
                           typename Types<Scalar>::Vec6& f) {
  using std::sqrt;
  const Scalar vx = nu_r[0], vy = nu_r[1], vz = nu_r[2];
  const Scalar wx = nu_r[3], wy = nu_r[4], wz = nu_r[5];
  // In chunks: each strip's wrench first, in a loop without dependences between strips
  // (which the compiler vectorizes), then the sums in strip order (the same sums, in the
  // same order, as one loop would make).
  constexpr int kChunk = 64;
  Scalar D[6][kChunk];
  Scalar f0 = 0, f1 = 0, f2 = 0, f3 = 0, f4 = 0, f5 = 0;
  for (int k0 = begin; k0 < end; k0 += kChunk) {
    const int n = std::min(kChunk, end - k0);
    const Scalar* rx = s.rx.data() + k0; const Scalar* ry = s.ry.data() + k0;
    const Scalar* rz = s.rz.data() + k0; const Scalar* ex = s.ex.data() + k0;
    const Scalar* ey = s.ey.data() + k0; const Scalar* ez = s.ez.data() + k0;
    const Scalar* mx = s.mx.data() + k0; const Scalar* my = s.my.data() + k0;
    const Scalar* mz = s.mz.data() + k0; const Scalar* beta = s.beta.data() + k0;
    const Scalar* alpha = s.alpha.data() + k0; const Scalar* coef = s.coef.data() + k0;
    const Scalar* scale = s.scale.data() + k0;
    for (int k = 0; k < n; ++k) {
      const Scalar Ux = -(vx + wy * rz[k] - wz * ry[k]);
      const Scalar Uy = -(vy + wz * rx[k] - wx * rz[k]);
      const Scalar Uz = -(vz + wx * ry[k] - wy * rx[k]);
      const Scalar un = beta[k] * (Ux * ex[k] + Uy * ey[k] + Uz * ez[k]);
      const Scalar al = alpha[k];
      const Scalar ox = al * Ux + un * ex[k], oy = al * Uy + un * ey[k], oz = al * Uz + un * ez[k];
      const Scalar cf = coef[k] * sqrt(ox * ox + oy * oy + oz * oz);
      const Scalar dx = cf * ox, dy = cf * oy, dz = cf * oz;
      const Scalar sc = scale[k];
      D[0][k] = sc * dx;
      D[1][k] = sc * dy;
      D[2][k] = sc * dz;
      D[3][k] = my[k] * dz - mz[k] * dy;
      D[4][k] = mz[k] * dx - mx[k] * dz;
      D[5][k] = mx[k] * dy - my[k] * dx;
    }
    for (int k = 0; k < n; ++k) {
      f0 += D[0][k];
      f1 += D[1][k];
      f2 += D[2][k];
      f3 += D[3][k];
      f4 += D[4][k];
      f5 += D[5][k];
    }
  }
  f[0] += f0;
  f[1] += f1;
  f[2] += f2;
  f[3] += f3;
  f[4] += f4;
  f[5] += f5;
}

// Drag of the closed-form lines, eqs. 40.5-40.7 integrated exactly: on a line of
// normal n, center c and axis a, u(s) = alpha + beta s with alpha = -(v . n + w .
// (c x n)), beta = -w . (a x n); force s k K0 n, moment k (K0 c_m + K1 a x n) with
// c_m the moment's c x n + (s - 1) p x n (unscaled moment about the link origin).
template <typename Scalar>
inline void add_line_drag(const std::vector<Line<Scalar>>& lines, int begin, int end,
                          const typename Types<Scalar>::Vec6& nu_r,
                          typename Types<Scalar>::Vec6& f) {
  const auto v = nu_r.template head<3>();
  const auto w = nu_r.template tail<3>();
  for (int k = begin; k < end; ++k) {
    const Line<Scalar>& l = lines[k];
    const Scalar alpha = -(v.dot(l.n) + w.dot(l.cn));
    const Scalar beta = -w.dot(l.an);
    Scalar K0, K1;
    signed_square_moments(alpha, beta, l.h, K0, K1);
    K0 *= l.k;
    K1 *= l.k;
    f.template head<3>() += (l.scale * K0) * l.n;
    f.template tail<3>() += K0 * l.cn_moment + K1 * l.an;
  }
}

// The damping law of one link (hydrodynamics/damping.py, Fossen 2011 eqs.
// 6.57-6.62): -(D_L nu_r + u_r D_LFS nu_r + Q (|nu_r| nu_r)) in the link frame,
// mapped into J and accumulated into f.
template <typename Scalar>
inline void add_damping_law(const DampingLaw<Scalar>& d, const typename Types<Scalar>::Vec6& nu_r_J,
                            typename Types<Scalar>::Vec6& f) {
  using T = Types<Scalar>;
  using std::abs;
  using Motion = pinocchio::MotionTpl<Scalar, 0>;
  using Force = pinocchio::ForceTpl<Scalar, 0>;
  typename T::Vec6 nu;
  if (d.identity)
    nu = nu_r_J;
  else
    nu = d.jMl.actInv(Motion(nu_r_J)).toVector();
  typename T::Vec6 sq;
  for (int c = 0; c < 6; ++c) sq[c] = abs(nu[c]) * nu[c];
  const typename T::Vec6 w_L = -(d.linear * nu + nu[0] * (d.forward * nu) + d.quadratic * sq);
  if (d.identity)
    f += w_L;
  else
    f += d.jMl.act(Force(w_L)).toVector();
}

// All drag of one joint (strips, lines, damping laws), applied, in J.
template <typename Scalar>
inline typename Types<Scalar>::Vec6 drag_wrench(const HydroModel<Scalar>& hm,
                                                const JointHydro<Scalar>& jh,
                                                const typename Types<Scalar>::Vec6& nu_r) {
  typename Types<Scalar>::Vec6 f = Types<Scalar>::Vec6::Zero();
  add_strip_drag(hm.strips, jh.strip_begin, jh.strip_end, nu_r, f);
  add_line_drag(hm.lines, jh.line_begin, jh.line_end, nu_r, f);
  for (const auto& d : jh.damping) add_damping_law(d, nu_r, f);
  return f;
}

// A vertical force F z at the point whose first moment is m (F z at c, m = F c):
// the wrench [F z; m x z] with z the world's up axis in J. Eq. 40.9: buoyancy is
// (rho g V, rho g V c_B), gravity (-g m, -g m c_G).
template <typename Scalar>
inline typename Types<Scalar>::Vec6 vertical_wrench(const Scalar& F,
                                                    const typename Types<Scalar>::Vec3& moment,
                                                    const typename Types<Scalar>::Vec3& z_J) {
  typename Types<Scalar>::Vec6 out;
  out.template head<3>() = F * z_J;
  out.template tail<3>() = moment.cross(z_J);
  return out;
}

}  // namespace uvms
