// The Jacobians of the hydrodynamic laws of laws.hpp, per joint in the joint frame J.
//
// Exact derivatives of the same formulas (no finite differences), for the tangent
// recursions of derivatives.hpp:
//  * drag_jacobian: dF/dnu_r (6x6) of drag_wrench (strips, closed-form lines,
//    damping laws) with respect to the relative twist nu_r;
//  * added_mass_bias_jacobians: d b_A / d nu_r (6x6) and d b_A / d c_J (6x3);
//  * vertical_wrench_jacobian: d W / d xi (6x3) of vertical_wrench under a rotation
//    xi of J (the world's up axis seen from J turns as dz = z x xi).
// Every law is C^1: |u| u has the continuous derivative 2|u| (strips: d(|o| o)/do =
// |o| I + o o^T / |o|, zero at o = 0; lines: the moments of |u| from the same
// closed form, by forward-mode dual numbers through signed_square_moments; damping:
// 2 |nu_j|). So the derivatives exist everywhere and are continuous; at a state
// where a normal flow is exactly zero the value is the common limit of both sides
// (the second derivative jumps there). Checked against central differences of the
// numpy reference (tests/derivatives) and, with the fluid off, equal to Pinocchio's
// computeRNEADerivatives / computeABADerivatives (tests/native/test_derivatives.py).
#pragma once

#include <cmath>

#include "laws.hpp"

namespace uvms {

template <typename Scalar>
struct JacobianTypes {
  using Mat63 = Eigen::Matrix<Scalar, 6, 3>;
};

// [x]_x: the cross-product matrix, [x]_x y = x x y.
template <typename Scalar>
inline typename Types<Scalar>::Mat3 skew(const typename Types<Scalar>::Vec3& x) {
  typename Types<Scalar>::Mat3 out;
  out << Scalar(0), -x[2], x[1], x[2], Scalar(0), -x[0], -x[1], x[0], Scalar(0);
  return out;
}

// m x* f as a linear map of f: [[w]_x, 0; [v]_x, [w]_x] for m = [v; w].
template <typename Scalar>
inline typename Types<Scalar>::Mat6 force_cross_matrix(const typename Types<Scalar>::Vec6& m) {
  using T = Types<Scalar>;
  const typename T::Mat3 W = skew<Scalar>(m.template tail<3>());
  typename T::Mat6 out;
  out.template block<3, 3>(0, 0) = W;
  out.template block<3, 3>(0, 3).setZero();
  out.template block<3, 3>(3, 0) = skew<Scalar>(m.template head<3>());
  out.template block<3, 3>(3, 3) = W;
  return out;
}

// m x* f as a linear map of m: [0, -[f_l]_x; -[f_l]_x, -[f_a]_x] for f = [f_l; f_a].
template <typename Scalar>
inline typename Types<Scalar>::Mat6 force_cross_matrix_of_motion(
    const typename Types<Scalar>::Vec6& f) {
  using T = Types<Scalar>;
  const typename T::Mat3 L = skew<Scalar>(f.template head<3>());
  typename T::Mat6 out;
  out.template block<3, 3>(0, 0).setZero();
  out.template block<3, 3>(0, 3) = -L;
  out.template block<3, 3>(3, 0) = -L;
  out.template block<3, 3>(3, 3) = -skew<Scalar>(f.template tail<3>());
  return out;
}

// d/dnu (nu x* (I nu)) = [nu x*] I + (I nu) bar-x*, for any 6x6 I.
template <typename Scalar>
inline typename Types<Scalar>::Mat6 gyroscopic_jacobian(const typename Types<Scalar>::Mat6& I,
                                                        const typename Types<Scalar>::Vec6& nu) {
  return force_cross_matrix<Scalar>(nu) * I +
         force_cross_matrix_of_motion<Scalar>((I * nu).eval());
}

// A number with two directional derivatives (forward-mode AD), enough for
// signed_square_moments (+, -, *, /, abs and comparisons by value).
template <typename Scalar>
struct Dual2 {
  Scalar v, d0, d1;
  Dual2(Scalar value = Scalar(0), Scalar da = Scalar(0), Scalar db = Scalar(0))  // NOLINT
      : v(value), d0(da), d1(db) {}
  friend Dual2 operator+(const Dual2& a, const Dual2& b) { return {a.v + b.v, a.d0 + b.d0, a.d1 + b.d1}; }
  friend Dual2 operator-(const Dual2& a, const Dual2& b) { return {a.v - b.v, a.d0 - b.d0, a.d1 - b.d1}; }
  friend Dual2 operator-(const Dual2& a) { return {-a.v, -a.d0, -a.d1}; }
  friend Dual2 operator*(const Dual2& a, const Dual2& b) {
    return {a.v * b.v, a.d0 * b.v + a.v * b.d0, a.d1 * b.v + a.v * b.d1};
  }
  friend Dual2 operator/(const Dual2& a, const Dual2& b) {
    const Scalar q = a.v / b.v;
    return {q, (a.d0 - q * b.d0) / b.v, (a.d1 - q * b.d1) / b.v};
  }
  friend Dual2 abs(const Dual2& a) { return a.v < Scalar(0) ? -a : a; }
  friend bool operator>(const Dual2& a, const Dual2& b) { return a.v > b.v; }
  friend bool operator<(const Dual2& a, const Dual2& b) { return a.v < b.v; }
  friend bool operator>=(const Dual2& a, const Dual2& b) { return a.v >= b.v; }
};

// Adds dF/dnu_r of the strips [begin, end) to J (add_strip_drag): with U = -(v + w x r),
// o = P U (P = alpha I + beta e e^T) and H = coef (|o| I + o o^T / |o|) P, the force
// rows sc H dU/dnu and the moment rows [m]_x H dU/dnu, dU/dnu = [-I, [r]_x].
template <typename Scalar>
inline void add_strip_jacobian(const Strips<Scalar>& s, int begin, int end,
                               const typename Types<Scalar>::Vec6& nu_r,
                               typename Types<Scalar>::Mat6& J) {
  using T = Types<Scalar>;
  using std::sqrt;
  const typename T::Vec3 v = nu_r.template head<3>(), w = nu_r.template tail<3>();
  for (int k = begin; k < end; ++k) {
    const typename T::Vec3 r(s.rx[k], s.ry[k], s.rz[k]), e(s.ex[k], s.ey[k], s.ez[k]),
        m(s.mx[k], s.my[k], s.mz[k]);
    const typename T::Vec3 U = -(v + w.cross(r));
    const Scalar al = s.alpha[k], be = s.beta[k];
    const typename T::Vec3 o = al * U + (be * U.dot(e)) * e;
    const Scalar no = sqrt(o.squaredNorm());
    if (!(no > Scalar(0))) continue;  // d(|o| o)/do = 0 at o = 0
    const typename T::Mat3 P = al * T::Mat3::Identity() + be * e * e.transpose();
    const typename T::Mat3 H =
        s.coef[k] * (no * T::Mat3::Identity() + (o * o.transpose()) / no) * P;
    const typename T::Mat3 Hr = H * skew<Scalar>(r);
    const typename T::Mat3 mx = skew<Scalar>(m);
    const Scalar sc = s.scale[k];
    J.template block<3, 3>(0, 0) -= sc * H;
    J.template block<3, 3>(0, 3) += sc * Hr;
    J.template block<3, 3>(3, 0) -= mx * H;
    J.template block<3, 3>(3, 3) += mx * Hr;
  }
}

// Adds dF/dnu_r of the closed-form lines [begin, end) to J (add_line_drag): the
// derivatives of (K0, K1) in (alpha, beta) by Dual2 through signed_square_moments,
// with d alpha/d nu = -[n; c x n] and d beta/d nu = -[0; a x n].
template <typename Scalar>
inline void add_line_jacobian(const std::vector<Line<Scalar>>& lines, int begin, int end,
                              const typename Types<Scalar>::Vec6& nu_r,
                              typename Types<Scalar>::Mat6& J) {
  using T = Types<Scalar>;
  using D = Dual2<Scalar>;
  const auto v = nu_r.template head<3>();
  const auto w = nu_r.template tail<3>();
  for (int k = begin; k < end; ++k) {
    const Line<Scalar>& l = lines[k];
    const D alpha(-(v.dot(l.n) + w.dot(l.cn)), Scalar(1), Scalar(0));
    const D beta(-w.dot(l.an), Scalar(0), Scalar(1));
    D K0, K1;
    signed_square_moments<D>(alpha, beta, D(l.h), K0, K1);
    typename T::Vec6 dalpha, dbeta;
    dalpha << -l.n, -l.cn;
    dbeta << T::Vec3::Zero(), -l.an;
    const typename T::Vec6 dK0 = l.k * (K0.d0 * dalpha + K0.d1 * dbeta);
    const typename T::Vec6 dK1 = l.k * (K1.d0 * dalpha + K1.d1 * dbeta);
    J.template topRows<3>() += (l.scale * l.n) * dK0.transpose();
    J.template bottomRows<3>() += l.cn_moment * dK0.transpose() + l.an * dK1.transpose();
  }
}

// Adds dF/dnu_r of one link's damping law to J (add_damping_law): in the link frame
// d/dnu of -(D_L nu + nu_0 D_LFS nu + Q (|nu| nu)) is
// -(D_L + (D_LFS nu) e_0^T + nu_0 D_LFS + Q diag(2 |nu|)), mapped by the link's
// placement (motion in, force out).
template <typename Scalar>
inline void add_damping_jacobian(const DampingLaw<Scalar>& d,
                                 const typename Types<Scalar>::Vec6& nu_r_J,
                                 typename Types<Scalar>::Mat6& J) {
  using T = Types<Scalar>;
  using std::abs;
  using Motion = pinocchio::MotionTpl<Scalar, 0>;
  typename T::Vec6 nu;
  if (d.identity)
    nu = nu_r_J;
  else
    nu = d.jMl.actInv(Motion(nu_r_J)).toVector();
  typename T::Mat6 J_L = -(d.linear + nu[0] * d.forward);
  J_L.col(0) -= d.forward * nu;
  for (int c = 0; c < 6; ++c) J_L.col(c) -= (Scalar(2) * abs(nu[c])) * d.quadratic.col(c);
  if (d.identity) {
    J += J_L;
  } else {
    const typename T::Mat6 force_out = d.jMl.toDualActionMatrix();
    const typename T::Mat6 motion_in = d.jMl.inverse().toActionMatrix();
    J.noalias() += force_out * J_L * motion_in;
  }
}

// dF/dnu_r of drag_wrench (all drag of one joint, applied, in J).
template <typename Scalar>
inline typename Types<Scalar>::Mat6 drag_jacobian(const HydroModel<Scalar>& hm,
                                                  const JointHydro<Scalar>& jh,
                                                  const typename Types<Scalar>::Vec6& nu_r) {
  typename Types<Scalar>::Mat6 J = Types<Scalar>::Mat6::Zero();
  add_strip_jacobian(hm.strips, jh.strip_begin, jh.strip_end, nu_r, J);
  add_line_jacobian(hm.lines, jh.line_begin, jh.line_end, nu_r, J);
  for (const auto& d : jh.damping) add_damping_jacobian(d, nu_r, J);
  return J;
}

// The Jacobians of added_mass_bias: b_A = M_A [w x c; 0] + nu_r x* (M_A nu_r), so
// d b_A / d nu_r = [nu_r x*] M_A + (M_A nu_r) bar-x* - [0, M_A[:, :3] [c]_x] and
// d b_A / d c = M_A[:, :3] [w]_x.
template <typename Scalar>
inline void added_mass_bias_jacobians(const typename Types<Scalar>::Mat6& MA,
                                      const typename Types<Scalar>::Vec6& nu_r,
                                      const typename Types<Scalar>::Vec3& c_J,
                                      typename Types<Scalar>::Mat6& d_nu,
                                      typename JacobianTypes<Scalar>::Mat63& d_c) {
  d_nu = gyroscopic_jacobian<Scalar>(MA, nu_r);
  d_nu.template rightCols<3>().noalias() -= MA.template leftCols<3>() * skew<Scalar>(c_J);
  d_c.noalias() = MA.template leftCols<3>() * skew<Scalar>(nu_r.template tail<3>());
}

// d W / d xi of vertical_wrench(F, m, z) = [F z; m x z] when J turns by xi (small
// rotation in J): dz = z x xi = [z]_x xi, so dW = [F [z]_x; [m]_x [z]_x] xi.
template <typename Scalar>
inline typename JacobianTypes<Scalar>::Mat63 vertical_wrench_jacobian(
    const Scalar& F, const typename Types<Scalar>::Vec3& moment,
    const typename Types<Scalar>::Vec3& z_J) {
  typename JacobianTypes<Scalar>::Mat63 out;
  const typename Types<Scalar>::Mat3 Z = skew<Scalar>(z_J);
  out.template topRows<3>() = F * Z;
  out.template bottomRows<3>() = skew<Scalar>(moment) * Z;
  return out;
}

}  // namespace uvms
