// The hydrodynamic laws as body wrenches in a joint frame J, each law's value and its
// Jacobian together, templated on the scalar.
//
// The numpy reference of every law is in hydrodynamics/ (the specification); these
// are the same formulas, evaluated on the constants of hydro_model.hpp, and are
// checked against the reference term by term (tests/dynamics/test_kernel.py). All
// twists and wrenches are [linear; angular] (Pinocchio's order), in J, about J's
// origin. "Applied" wrenches act on the body (the paper's F_r sign).
//
// The Jacobians (for the tangent recursions of derivatives.hpp) are exact derivatives
// of the same formulas, computed from the same relative flow (each law's *_flow
// helper, shared by its value and its Jacobian):
//  * drag_jacobian: dF/dnu_r (6x6) of drag_wrench (strips, closed-form lines,
//    damping laws) with respect to the relative twist nu_r;
//  * added_mass_bias_jacobians: d b_A / d nu_r (6x6) and d b_A / d c_J (6x3);
//  * vertical_wrench_jacobian: d W / d xi (6x3) of vertical_wrench under a rotation
//    xi of J (the world's up axis seen from J turns as dz = z x xi).
// Every law is C^1: |u| u has the continuous derivative 2|u| (strips: d(|o| o)/do =
// |o| I + o o^T / |o|, zero at o = 0; lines: the moments of |u| from the same closed
// form, by forward-mode dual numbers through signed_square_moments; damping:
// 2 |nu_j|). So the derivatives exist everywhere and are continuous; at a state where
// a normal flow is exactly zero the value is the common limit of both sides (the
// second derivative jumps there). Checked against central differences of the numpy
// reference (tests/derivatives) and, with the fluid off, equal to Pinocchio's
// computeRNEADerivatives / computeABADerivatives (tests/native/test_derivatives.py).
//
// The scalar template is real: law_autodiff.cpp instantiates every law with Eigen's
// AutoDiffScalar and tests/native/test_law_jacobians.py checks each hand-written
// Jacobian against it (docs/design.md, "The compiled core's scalar"). The recursions
// (recursions.hpp) keep Pinocchio's template shape but are instantiated for double
// only: their finiteness checks (std::isfinite) are the double path's.
#pragma once

#include <algorithm>
#include <cmath>

#include <pinocchio/spatial/force.hpp>
#include <pinocchio/spatial/motion.hpp>
#include <pinocchio/spatial/skew.hpp>

#include "hydro_model.hpp"

namespace uvms {

// ------------------------------------------------------------- spatial algebra
// Pinocchio's where it exists: pinocchio::skew, MotionTpl::toActionMatrix (m x) and
// toDualActionMatrix (m x*); the one map it has no public function for:
// m x* f as a linear map of m: [0, -[f_l]_x; -[f_l]_x, -[f_a]_x] for f = [f_l; f_a]
// (Pinocchio's addForceCrossMatrix, rnea-derivatives.hxx, writes the same blocks).
template <typename Scalar>
inline typename Types<Scalar>::Mat6 force_cross_matrix_of_motion(
    const typename Types<Scalar>::Vec6& f) {
  using T = Types<Scalar>;
  const typename T::Mat3 L = pinocchio::skew(f.template head<3>());
  typename T::Mat6 out;
  out.template block<3, 3>(0, 0).setZero();
  out.template block<3, 3>(0, 3) = -L;
  out.template block<3, 3>(3, 0) = -L;
  out.template block<3, 3>(3, 3) = -pinocchio::skew(f.template tail<3>());
  return out;
}

// [m x] (motion) and [m x*] (force) of a twist m, by Pinocchio.
template <typename Scalar>
inline typename Types<Scalar>::Mat6 motion_cross_matrix(const typename Types<Scalar>::Vec6& m) {
  return pinocchio::MotionTpl<Scalar, 0>(m).toActionMatrix();
}
template <typename Scalar>
inline typename Types<Scalar>::Mat6 force_cross_matrix(const typename Types<Scalar>::Vec6& m) {
  return pinocchio::MotionTpl<Scalar, 0>(m).toDualActionMatrix();
}

// d/dnu (nu x* (I nu)) = [nu x*] I + (I nu) bar-x*, for any 6x6 I; [nu x*] I column by
// column (nu x* f = (w x f_l, v x f_l + w x f_a) for nu = (v, w)), not as a 6 x 6 product.
template <typename Scalar>
inline typename Types<Scalar>::Mat6 gyroscopic_jacobian(const typename Types<Scalar>::Mat6& I,
                                                        const typename Types<Scalar>::Vec6& nu) {
  using Vec3 = typename Types<Scalar>::Vec3;
  typename Types<Scalar>::Mat6 out = force_cross_matrix_of_motion<Scalar>((I * nu).eval());
  const Vec3 v = nu.template head<3>(), w = nu.template tail<3>();
  for (int c = 0; c < 6; ++c) {
    const Vec3 f = I.col(c).template head<3>(), n = I.col(c).template tail<3>();
    out.col(c).template head<3>() += w.cross(f);
    out.col(c).template tail<3>() += v.cross(f) + w.cross(n);
  }
  return out;
}

// ------------------------------------------------------- added mass, eq. 40.2
// Added-mass velocity terms with a current fixed in W:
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

// Its Jacobians: d b_A / d nu_r = [nu_r x*] M_A + (M_A nu_r) bar-x* - [0, M_A[:, :3] [c]_x]
// and d b_A / d c = M_A[:, :3] [w]_x.
template <typename Scalar>
inline void added_mass_bias_jacobians(const typename Types<Scalar>::Mat6& MA,
                                      const typename Types<Scalar>::Vec6& nu_r,
                                      const typename Types<Scalar>::Vec3& c_J,
                                      typename Types<Scalar>::Mat6& d_nu,
                                      typename Types<Scalar>::Mat63& d_c) {
  d_nu = gyroscopic_jacobian<Scalar>(MA, nu_r);
  d_nu.template rightCols<3>().noalias() -= MA.template leftCols<3>() * pinocchio::skew(c_J);
  d_c.noalias() = MA.template leftCols<3>() * pinocchio::skew(nu_r.template tail<3>());
}

// ------------------------------------------------------- strips, eqs. 40.3-40.8
// The relative flow at strip k: U = -(v_r + w x r) at its point r and the projected
// flow o = alpha U + beta (U . e) e along its axis e.
template <typename Scalar>
struct StripFlow {
  Scalar Ux, Uy, Uz, ox, oy, oz;
};
template <typename Scalar>
inline StripFlow<Scalar> strip_flow(const Strips<Scalar>& s, int k, const Scalar& vx,
                                    const Scalar& vy, const Scalar& vz, const Scalar& wx,
                                    const Scalar& wy, const Scalar& wz) {
  StripFlow<Scalar> f;
  f.Ux = -(vx + wy * s.rz[k] - wz * s.ry[k]);
  f.Uy = -(vy + wz * s.rx[k] - wx * s.rz[k]);
  f.Uz = -(vz + wx * s.ry[k] - wy * s.rx[k]);
  const Scalar un = s.beta[k] * (f.Ux * s.ex[k] + f.Uy * s.ey[k] + f.Uz * s.ez[k]);
  const Scalar al = s.alpha[k];
  f.ox = al * f.Ux + un * s.ex[k];
  f.oy = al * f.Uy + un * s.ey[k];
  f.oz = al * f.Uz + un * s.ez[k];
  return f;
}

// Drag of the strips [begin, end) of one joint: on strip k the force sc * coef |o| o,
// the moment m x (coef |o| o) about J's origin, m the strip's moment arm
// (hydrodynamics/drag.py scales the force by sc but not the moment about the link
// origin). Accumulated into f (applied, J frame).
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
    for (int k = 0; k < n; ++k) {
      const int i = k0 + k;
      const StripFlow<Scalar> o = strip_flow(s, i, vx, vy, vz, wx, wy, wz);
      const Scalar cf = s.coef[i] * sqrt(o.ox * o.ox + o.oy * o.oy + o.oz * o.oz);
      const Scalar dx = cf * o.ox, dy = cf * o.oy, dz = cf * o.oz;
      const Scalar sc = s.scale[i];
      D[0][k] = sc * dx;
      D[1][k] = sc * dy;
      D[2][k] = sc * dz;
      D[3][k] = s.my[i] * dz - s.mz[i] * dy;
      D[4][k] = s.mz[i] * dx - s.mx[i] * dz;
      D[5][k] = s.mx[i] * dy - s.my[i] * dx;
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

// Adds dF/dnu_r of the strips [begin, end) to J: with o = P U (P = alpha I + beta e e^T)
// and H = coef (|o| I + o o^T / |o|) P, the force rows sc H dU/dnu and the moment rows
// [m]_x H dU/dnu, dU/dnu = [-I, [r]_x]. Expanded, H = a0 I + a1 o o^T + a2 e e^T
// + a3 o e^T (a0 = alpha coef |o|, a1 = alpha coef / |o|, a2 = beta coef |o|, a3 = beta
// coef (o . e) / |o|; all 0 at o = 0, where d(|o| o)/do = 0), and with (u v^T) [r]_x =
// u (v x r)^T, [m]_x (u v^T) = (m x u) v^T the four 3 x 3 blocks are sums of outer
// products. As add_strip_drag, in chunks: each strip's 36 entries first, in a loop
// without dependences between strips that the compiler vectorizes, then the sums.
template <typename Scalar>
inline void add_strip_jacobian(const Strips<Scalar>& s, int begin, int end,
                               const typename Types<Scalar>::Vec6& nu_r,
                               typename Types<Scalar>::Mat6& J) {
  using std::sqrt;
  constexpr int kChunk = 16;
  // per strip, row-major: sc H, sc H [r]_x, [m]_x H, [m]_x H [r]_x
  Scalar B[36][kChunk];
  Scalar sum[36] = {};
  for (int k0 = begin; k0 < end; k0 += kChunk) {
    const int n = std::min(kChunk, end - k0);
    for (int k = 0; k < n; ++k) {
      const int i = k0 + k;
      const StripFlow<Scalar> f =
          strip_flow(s, i, nu_r[0], nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5]);
      const Scalar ox = f.ox, oy = f.oy, oz = f.oz;
      const Scalar ex = s.ex[i], ey = s.ey[i], ez = s.ez[i];
      const Scalar rx = s.rx[i], ry = s.ry[i], rz = s.rz[i];
      const Scalar mx = s.mx[i], my = s.my[i], mz = s.mz[i];
      const Scalar no = sqrt(ox * ox + oy * oy + oz * oz);
      const Scalar flow = no > Scalar(0) ? Scalar(1) : Scalar(0);  // a select, no branch
      const Scalar inv = flow / (no + (Scalar(1) - flow));         // 1 / |o|, or 0 at o = 0
      const Scalar cn = s.coef[i] * no, ci = s.coef[i] * inv;
      const Scalar a0 = s.alpha[i] * cn, a1 = s.alpha[i] * ci, a2 = s.beta[i] * cn,
                   a3 = s.beta[i] * ci * (ox * ex + oy * ey + oz * ez);
      // H's rows (u = a1 o + a3 o... per outer product): H = a0 I + o (a1 o + a3 e)^T
      // + a2 e e^T, so H = a0 I + o p^T + e q^T with p = a1 o + a3 e, q = a2 e
      const Scalar px = a1 * ox + a3 * ex, py = a1 * oy + a3 * ey, pz = a1 * oz + a3 * ez;
      const Scalar qx = a2 * ex, qy = a2 * ey, qz = a2 * ez;
      // p x r, q x r (H [r]_x = a0 [r]_x + o (p x r)^T + e (q x r)^T)
      const Scalar prx = py * rz - pz * ry, pry = pz * rx - px * rz, prz = px * ry - py * rx;
      const Scalar qrx = qy * rz - qz * ry, qry = qz * rx - qx * rz, qrz = qx * ry - qy * rx;
      // m x o, m x e ([m]_x H = a0 [m]_x + (m x o) p^T + (m x e) q^T)
      const Scalar mox = my * oz - mz * oy, moy = mz * ox - mx * oz, moz = mx * oy - my * ox;
      const Scalar mex = my * ez - mz * ey, mey = mz * ex - mx * ez, mez = mx * ey - my * ex;
      const Scalar sc = s.scale[i], mr = mx * rx + my * ry + mz * rz;
      // row-major entries (a, b), written out so that the loop vectorizes; R0, M0 the
      // entries of [r]_x, [m]_x
      B[0][k] = sc * (a0 + ox * px + ex * qx);
      B[9][k] = sc * (ox * prx + ex * qrx);
      B[18][k] = mox * px + mex * qx;
      B[27][k] = a0 * (rx * mx - mr) + mox * prx + mex * qrx;
      B[1][k] = sc * (ox * py + ex * qy);
      B[10][k] = sc * (a0 * (-rz) + ox * pry + ex * qry);
      B[19][k] = a0 * (-mz) + mox * py + mex * qy;
      B[28][k] = a0 * (rx * my) + mox * pry + mex * qry;
      B[2][k] = sc * (ox * pz + ex * qz);
      B[11][k] = sc * (a0 * (ry) + ox * prz + ex * qrz);
      B[20][k] = a0 * (my) + mox * pz + mex * qz;
      B[29][k] = a0 * (rx * mz) + mox * prz + mex * qrz;
      B[3][k] = sc * (oy * px + ey * qx);
      B[12][k] = sc * (a0 * (rz) + oy * prx + ey * qrx);
      B[21][k] = a0 * (mz) + moy * px + mey * qx;
      B[30][k] = a0 * (ry * mx) + moy * prx + mey * qrx;
      B[4][k] = sc * (a0 + oy * py + ey * qy);
      B[13][k] = sc * (oy * pry + ey * qry);
      B[22][k] = moy * py + mey * qy;
      B[31][k] = a0 * (ry * my - mr) + moy * pry + mey * qry;
      B[5][k] = sc * (oy * pz + ey * qz);
      B[14][k] = sc * (a0 * (-rx) + oy * prz + ey * qrz);
      B[23][k] = a0 * (-mx) + moy * pz + mey * qz;
      B[32][k] = a0 * (ry * mz) + moy * prz + mey * qrz;
      B[6][k] = sc * (oz * px + ez * qx);
      B[15][k] = sc * (a0 * (-ry) + oz * prx + ez * qrx);
      B[24][k] = a0 * (-my) + moz * px + mez * qx;
      B[33][k] = a0 * (rz * mx) + moz * prx + mez * qrx;
      B[7][k] = sc * (oz * py + ez * qy);
      B[16][k] = sc * (a0 * (rx) + oz * pry + ez * qry);
      B[25][k] = a0 * (mx) + moz * py + mez * qy;
      B[34][k] = a0 * (rz * my) + moz * pry + mez * qry;
      B[8][k] = sc * (a0 + oz * pz + ez * qz);
      B[17][k] = sc * (oz * prz + ez * qrz);
      B[26][k] = moz * pz + mez * qz;
      B[35][k] = a0 * (rz * mz - mr) + moz * prz + mez * qrz;
    }
    for (int c = 0; c < 36; ++c)
      for (int k = 0; k < n; ++k) sum[c] += B[c][k];
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      J(a, b) -= sum[3 * a + b];
      J(a, 3 + b) += sum[9 + 3 * a + b];
      J(3 + a, b) -= sum[18 + 3 * a + b];
      J(3 + a, 3 + b) += sum[27 + 3 * a + b];
    }
}

// ------------------------------------- closed-form lines (hydrodynamics/line_drag.py)
// (K0, K1) = (int |u| u ds, int s |u| u ds) for u = alpha + beta s on [-h, h]
// (signed_square_moments there): exact, each side of the root of u expanded about its
// midpoint so that no large terms cancel.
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

// The relative flow along a line of normal n, center c and axis a: u(s) = alpha + beta s
// with alpha = -(v . n + w . (c x n)), beta = -w . (a x n).
template <typename Scalar>
inline void line_flow(const Line<Scalar>& l, const typename Types<Scalar>::Vec6& nu_r,
                      Scalar& alpha, Scalar& beta) {
  alpha = -(nu_r.template head<3>().dot(l.n) + nu_r.template tail<3>().dot(l.cn));
  beta = -nu_r.template tail<3>().dot(l.an);
}

// Drag of the lines [begin, end), eqs. 40.5-40.7 integrated exactly: force s k K0 n,
// moment k (K0 c_m + K1 a x n) with c_m the moment's c x n + (s - 1) p x n (unscaled
// moment about the link origin).
template <typename Scalar>
inline void add_line_drag(const std::vector<Line<Scalar>>& lines, int begin, int end,
                          const typename Types<Scalar>::Vec6& nu_r,
                          typename Types<Scalar>::Vec6& f) {
  for (int k = begin; k < end; ++k) {
    const Line<Scalar>& l = lines[k];
    Scalar alpha, beta, K0, K1;
    line_flow(l, nu_r, alpha, beta);
    signed_square_moments(alpha, beta, l.h, K0, K1);
    K0 *= l.k;
    K1 *= l.k;
    f.template head<3>() += (l.scale * K0) * l.n;
    f.template tail<3>() += K0 * l.cn_moment + K1 * l.an;
  }
}

// Adds dF/dnu_r of the lines [begin, end) to J: the derivatives of (K0, K1) in (alpha,
// beta) by Dual2 through signed_square_moments, with d alpha/d nu = -[n; c x n] and
// d beta/d nu = -[0; a x n].
template <typename Scalar>
inline void add_line_jacobian(const std::vector<Line<Scalar>>& lines, int begin, int end,
                              const typename Types<Scalar>::Vec6& nu_r,
                              typename Types<Scalar>::Mat6& J) {
  using T = Types<Scalar>;
  using D = Dual2<Scalar>;
  for (int k = begin; k < end; ++k) {
    const Line<Scalar>& l = lines[k];
    Scalar a, b;
    line_flow(l, nu_r, a, b);
    D K0, K1;
    signed_square_moments<D>(D(a, Scalar(1), Scalar(0)), D(b, Scalar(0), Scalar(1)), D(l.h),
                             K0, K1);
    typename T::Vec6 dalpha, dbeta;
    dalpha << -l.n, -l.cn;
    dbeta << T::Vec3::Zero(), -l.an;
    const typename T::Vec6 dK0 = l.k * (K0.d0 * dalpha + K0.d1 * dbeta);
    const typename T::Vec6 dK1 = l.k * (K1.d0 * dalpha + K1.d1 * dbeta);
    J.template topRows<3>() += (l.scale * l.n) * dK0.transpose();
    J.template bottomRows<3>() += l.cn_moment * dK0.transpose() + l.an * dK1.transpose();
  }
}

// ----------------------------- the damping law (hydrodynamics/damping.py, Fossen 2011)
// The relative twist in the link frame L (eqs. 6.57-6.62 are written there).
template <typename Scalar>
inline typename Types<Scalar>::Vec6 damping_flow(const DampingLaw<Scalar>& d,
                                                 const typename Types<Scalar>::Vec6& nu_r_J) {
  if (d.identity) return nu_r_J;
  return d.jMl.actInv(pinocchio::MotionTpl<Scalar, 0>(nu_r_J)).toVector();
}

// -(D_L nu_r + u_r D_LFS nu_r + Q (|nu_r| nu_r)) in L, mapped into J, added to f.
template <typename Scalar>
inline void add_damping_law(const DampingLaw<Scalar>& d, const typename Types<Scalar>::Vec6& nu_r_J,
                            typename Types<Scalar>::Vec6& f) {
  using T = Types<Scalar>;
  using std::abs;
  const typename T::Vec6 nu = damping_flow(d, nu_r_J);
  typename T::Vec6 sq;
  for (int c = 0; c < 6; ++c) sq[c] = abs(nu[c]) * nu[c];
  const typename T::Vec6 w_L = -(d.linear * nu + nu[0] * (d.forward * nu) + d.quadratic * sq);
  if (d.identity)
    f += w_L;
  else
    f += d.jMl.act(pinocchio::ForceTpl<Scalar, 0>(w_L)).toVector();
}

// Adds its dF/dnu_r to J: in L, d/dnu of -(D_L nu + nu_0 D_LFS nu + Q (|nu| nu)) is
// -(D_L + (D_LFS nu) e_0^T + nu_0 D_LFS + Q diag(2 |nu|)), mapped by the link's
// placement (motion in, force out).
template <typename Scalar>
inline void add_damping_jacobian(const DampingLaw<Scalar>& d,
                                 const typename Types<Scalar>::Vec6& nu_r_J,
                                 typename Types<Scalar>::Mat6& J) {
  using T = Types<Scalar>;
  using std::abs;
  const typename T::Vec6 nu = damping_flow(d, nu_r_J);
  typename T::Mat6 J_L = -(d.linear + nu[0] * d.forward);
  J_L.col(0) -= d.forward * nu;
  for (int c = 0; c < 6; ++c) J_L.col(c) -= (Scalar(2) * abs(nu[c])) * d.quadratic.col(c);
  if (d.identity) {
    J += J_L;
  } else {
    const typename T::Mat6 force_out = d.jMl.toDualActionMatrix();
    const typename T::Mat6 motion_in = d.jMl.toActionMatrixInverse();
    J.noalias() += force_out * J_L * motion_in;
  }
}

// ------------------------------------------------------- all drag of one joint
// Applied, in J: the strips, the lines, the damping laws.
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

// dF/dnu_r of drag_wrench.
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

// ------------------------------------------------- buoyancy and gravity, eq. 40.9
// A vertical force F z at the point whose first moment is m (F z at c, m = F c): the
// wrench [F z; m x z] with z the world's up axis in J. Buoyancy is (rho g V,
// rho g V c_B), gravity (-g m, -g m c_G).
template <typename Scalar>
inline typename Types<Scalar>::Vec6 vertical_wrench(const Scalar& F,
                                                    const typename Types<Scalar>::Vec3& moment,
                                                    const typename Types<Scalar>::Vec3& z_J) {
  typename Types<Scalar>::Vec6 out;
  out.template head<3>() = F * z_J;
  out.template tail<3>() = moment.cross(z_J);
  return out;
}

// Its d W / d xi when J turns by xi (small rotation in J): dz = z x xi = [z]_x xi, so
// dW = [F [z]_x; [m]_x [z]_x] xi.
template <typename Scalar>
inline typename Types<Scalar>::Mat63 vertical_wrench_jacobian(
    const Scalar& F, const typename Types<Scalar>::Vec3& moment,
    const typename Types<Scalar>::Vec3& z_J) {
  typename Types<Scalar>::Mat63 out;
  const typename Types<Scalar>::Mat3 Z = pinocchio::skew(z_J);
  out.template topRows<3>() = F * Z;
  out.template bottomRows<3>() = pinocchio::skew(moment) * Z;
  return out;
}

}  // namespace uvms
