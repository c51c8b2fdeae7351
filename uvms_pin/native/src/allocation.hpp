// Thrust allocation (uvms_pin/control/allocation.py): the thruster forces f [N] for a
// wanted vehicle wrench w = [R_C0; T_C0] [N, N m] in {0}, as the bounded least squares
//
//   min_f ||T f - w||^2 + eps ||f||^2   s.t.  lo <= f <= hi,   eps = r trace(T^T T) / n,
//
// i.e. the strictly convex box QP  min 1/2 f^T H f - g^T f  with H = T^T T + eps I and
// g = T^T w (T: the 6 x n thrust configuration matrix, r: the relative regularization).
// The unconstrained minimizer H^-1 g is the answer when it is within the limits;
// otherwise block principal pivoting for bounds (Judice & Pires 1994, "A block principal
// pivoting algorithm for large-scale strictly monotone linear complementarity
// problems") and, should it cycle, the primal active-set method for a strictly convex
// QP (Nocedal & Wright 2006, Numerical Optimization, Algorithm 16.3) specialized to
// bounds, which cannot. Both end at the exact optimum (KKT to round-off). Then the
// achieved wrench T f and each thruster's command through its inverse thrust curve
// (linear interpolation in a strictly increasing table, numpy.interp's formula,
// clipped to the command limits). Header-only, no state: safe from any thread.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "array_view.hpp"

namespace uvms::allocation {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// x solving H[free, free] x = rhs (rhs and x over the free indices); false when the
// block is not positive-definite (it is a principal block of an SPD H: round-off only).
inline bool solve_free(const Matrix& H, const std::vector<int>& free, const Vector& rhs,
                       Vector& x) {
  const int m = static_cast<int>(free.size());
  Matrix block(m, m);
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) block(a, b) = H(free[a], free[b]);
  Eigen::LLT<Matrix> llt(block);
  if (llt.info() != Eigen::Success) return false;
  x = llt.solve(rhs);
  return true;
}

// The box QP by block principal pivoting from the unconstrained minimizer f_free:
// guess which thrusters sit on which bound, solve for the others, then move every free
// one outside its limits onto it and free every bound one whose multiplier has the
// wrong sign, all at once. A held thruster (lo = hi: a disabled one at [0, 0]) is
// fixed throughout: its multiplier may have either sign. false after `passes` passes
// (it can cycle).
inline bool block_pivoting(const Matrix& H, const Vector& g, const Vector& lo, const Vector& hi,
                           const Vector& f_free, int passes, Vector& f) {
  const int n = static_cast<int>(g.size());
  std::vector<char> at_lo(n), at_hi(n);
  for (int k = 0; k < n; ++k) {
    at_lo[k] = f_free[k] < lo[k] || lo[k] == hi[k];  // a held thruster stays fixed
    at_hi[k] = !at_lo[k] && f_free[k] > hi[k];
  }
  std::vector<int> free, fixed;
  Vector rhs, x;
  for (int pass = 0; pass < passes; ++pass) {
    free.clear();
    fixed.clear();
    for (int k = 0; k < n; ++k) {
      if (at_lo[k]) {
        f[k] = lo[k];
        fixed.push_back(k);
      } else if (at_hi[k]) {
        f[k] = hi[k];
        fixed.push_back(k);
      } else {
        free.push_back(k);
      }
    }
    if (!free.empty()) {
      rhs.resize(static_cast<Eigen::Index>(free.size()));
      for (std::size_t a = 0; a < free.size(); ++a) {
        double s = g[free[a]];
        for (int b : fixed) s -= H(free[a], b) * f[b];
        rhs[static_cast<Eigen::Index>(a)] = s;
      }
      if (!solve_free(H, free, rhs, x)) return false;
      for (std::size_t a = 0; a < free.size(); ++a) f[free[a]] = x[static_cast<Eigen::Index>(a)];
    }
    const Vector grad = H * f - g;
    bool changed = false;
    for (int k = 0; k < n; ++k) {
      const bool is_free = !(at_lo[k] || at_hi[k]);
      if (is_free && f[k] < lo[k]) {
        at_lo[k] = 1;
        changed = true;
      } else if (is_free && f[k] > hi[k]) {
        at_hi[k] = 1;
        changed = true;
      } else if (lo[k] < hi[k] && ((at_lo[k] && grad[k] < 0.0) || (at_hi[k] && grad[k] > 0.0))) {
        at_lo[k] = at_hi[k] = 0;
        changed = true;
      }
    }
    if (!changed) return true;
  }
  return false;
}

// argmin 1/2 f^T H f - g^T f on lo <= f <= hi (H positive-definite) by the primal
// active-set method, started at clip(f_free) with the clipped entries in the working
// set: solve for the free thrusters with the others fixed, step to the first bound
// met, free the fixed thruster whose multiplier is the most negative (a held one,
// lo = hi, is never freed). false when it
// has not converged in 10 n + 10 iterations (it does in at most a few n).
inline bool active_set(const Matrix& H, const Vector& g, const Vector& lo, const Vector& hi,
                       const Vector& f_free, Vector& f) {
  const int n = static_cast<int>(g.size());
  std::vector<char> fixed(n);
  for (int k = 0; k < n; ++k) {
    f[k] = std::min(std::max(f_free[k], lo[k]), hi[k]);
    fixed[k] = f_free[k] < lo[k] || f_free[k] > hi[k] || lo[k] == hi[k];
  }
  const double scale = 1e-12 * (1.0 + g.cwiseAbs().maxCoeff() + H.cwiseAbs().maxCoeff());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<int> free;
  Vector rhs, x, p(n);
  for (int it = 0; it < 10 * n + 10; ++it) {
    const Vector grad = H * f - g;
    free.clear();
    for (int k = 0; k < n; ++k)
      if (!fixed[k]) free.push_back(k);
    p.setZero();
    if (!free.empty()) {
      rhs.resize(static_cast<Eigen::Index>(free.size()));
      for (std::size_t a = 0; a < free.size(); ++a) rhs[static_cast<Eigen::Index>(a)] = grad[free[a]];
      if (!solve_free(H, free, rhs, x)) return false;
      for (std::size_t a = 0; a < free.size(); ++a) p[free[a]] = -x[static_cast<Eigen::Index>(a)];
    }
    if (p.cwiseAbs().maxCoeff() <= scale * (1.0 + f.cwiseAbs().maxCoeff())) {
      // multipliers of the fixed bounds: >= 0 at the optimum
      int k_min = -1;
      double lam_min = kInf;
      for (int k = 0; k < n; ++k) {
        if (!fixed[k] || lo[k] == hi[k]) continue;  // a held thruster's multiplier is free
        const double lam = f[k] <= lo[k] ? grad[k] : -grad[k];
        if (lam < lam_min) {
          lam_min = lam;
          k_min = k;
        }
      }
      if (k_min < 0 || lam_min >= -scale) return true;
      fixed[k_min] = 0;
      continue;
    }
    int k_min = -1;
    double room_min = kInf;
    for (int k = 0; k < n; ++k) {
      if (fixed[k]) continue;
      const double room = p[k] > 0.0 ? (hi[k] - f[k]) / p[k]
                          : p[k] < 0.0 ? (lo[k] - f[k]) / p[k]
                                       : kInf;
      if (room < room_min) {
        room_min = room;
        k_min = k;
      }
    }
    const double alpha = std::min(1.0, room_min);
    f += alpha * p;
    if (alpha < 1.0) {
      f[k_min] = p[k_min] > 0.0 ? hi[k_min] : lo[k_min];
      fixed[k_min] = 1;
    }
  }
  return false;
}

// numpy.interp(x, xp, fp) for a strictly increasing xp of m >= 2 points: fp[0] below
// the table, fp[m - 1] above it, linear in between (numpy's formula, so the same bits).
inline double interp(double x, const double* xp, const double* fp, int m) {
  if (x <= xp[0]) return fp[0];
  if (x >= xp[m - 1]) return fp[m - 1];
  const int j = static_cast<int>(std::upper_bound(xp, xp + m, x) - xp) - 1;
  const double slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
  return slope * (x - xp[j]) + fp[j];
}

// The thrusters' inverse thrust curves: thruster k's table is the points
// curve_start[k] .. curve_start[k + 1] - 1 of (thrust [N], command); an empty range is
// no curve (the command is the force).
struct Curves {
  const std::int64_t* start;
  const double* thrust;
  const double* command;
  const double* min_command;
  const double* max_command;
};

// The allocation: f, the commands, the achieved wrench T f and which thrusters end on
// a limit (1) for the wanted wrench w. T is 6 x n, row-major. pivot_passes bounds the
// block principal pivoting before the active-set method takes over (0: the active-set
// method alone). kNOT_FINITE for a non-finite T or w (or results), kNOT_POSITIVE_DEFINITE
// when H is not (round-off only: eps > 0), kDIVERGED when the active-set method did not
// converge.
inline int allocate(int n, const double* T_data, const double* w_data, const double* lo_data,
                    const double* hi_data, double regularization, int pivot_passes,
                    const Curves& curves, double* forces, double* commands, double* wrench,
                    std::int8_t* at_limit) {
  const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> T(T_data, 6,
                                                                                       n);
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> w(w_data);
  const Eigen::Map<const Vector> lo(lo_data, n), hi(hi_data, n);
  if (!T.allFinite() || !w.allFinite()) return kNOT_FINITE;
  Matrix H = T.transpose() * T;
  const double eps = regularization * std::max(H.trace(), 1e-300) / n;
  H.diagonal().array() += eps;
  const Vector g = T.transpose() * w;
  Eigen::LLT<Matrix> llt(H);
  if (llt.info() != Eigen::Success) return kNOT_POSITIVE_DEFINITE;
  const Vector f_free = llt.solve(g);
  Vector f = f_free;
  bool outside = false;
  for (int k = 0; k < n; ++k) outside = outside || f_free[k] < lo[k] || f_free[k] > hi[k];
  for (int k = 0; k < n; ++k) at_limit[k] = 0;
  if (outside) {
    if (!block_pivoting(H, g, lo, hi, f_free, pivot_passes, f) &&
        !active_set(H, g, lo, hi, f_free, f))
      return kDIVERGED;
    for (int k = 0; k < n; ++k) at_limit[k] = f[k] <= lo[k] || f[k] >= hi[k];
  }
  const Eigen::Matrix<double, 6, 1> achieved = T * f;
  for (int r = 0; r < 6; ++r) wrench[r] = achieved[r];
  for (int k = 0; k < n; ++k) {
    forces[k] = f[k];
    const std::int64_t a = curves.start[k], b = curves.start[k + 1];
    const double c = a == b ? f[k]
                            : interp(f[k], curves.thrust + a, curves.command + a,
                                     static_cast<int>(b - a));
    commands[k] = std::min(std::max(c, curves.min_command[k]), curves.max_command[k]);
  }
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(forces[k]) || !std::isfinite(commands[k])) return kNOT_FINITE;
  return kOK;
}

// The entry of allocate with its arrays checked (kBAD_ARRAY otherwise): T (6, n), w
// (6,), force limits lo, hi (n,), regularization > 0, pivot_passes >= 0, the inverse
// thrust curves (starts (n + 1,) from 0, non-decreasing, to the tables' length, each
// curve empty or of 2 points at least; thrusts, commands) and the command limits (n,);
// outputs forces, commands (n,), the achieved wrench (6,), at_limit (n,).
inline int allocate_checked(In T, In w, In lo, In hi, double regularization, int pivot_passes,
                            InInts curve_start, In curve_thrust, In curve_command,
                            In min_command, In max_command, Out forces, Out commands,
                            Out wrench, OutBytes at_limit) {
  const std::ptrdiff_t n = T.dim(1);
  UVMS_CHECK_ARGUMENT_SIZES(
      T.is({6, -1}) && n >= 1 && w.is({6}) && lo.is({n}) && hi.is({n}) &&
      curve_start.is({n + 1}) && curve_thrust.is({-1}) &&
      curve_command.is({curve_thrust.dim(0)}) && min_command.is({n}) && max_command.is({n}) &&
      forces.is({n}) && commands.is({n}) && wrench.is({6}) && at_limit.is({n}) &&
      regularization > 0.0 && pivot_passes >= 0);
  const std::int64_t* s = curve_start.data;
  UVMS_CHECK_ARGUMENT_SIZES(s[0] == 0 && s[n] == curve_thrust.dim(0));
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::int64_t size = s[k + 1] - s[k];
    UVMS_CHECK_ARGUMENT_SIZES(size >= 0 && size != 1);
  }
  const Curves curves{s, curve_thrust.data, curve_command.data, min_command.data,
                      max_command.data};
  return allocate(static_cast<int>(n), T.data, w.data, lo.data, hi.data, regularization,
                  pivot_passes, curves, forces.data, commands.data, wrench.data, at_limit.data);
}

}  // namespace uvms::allocation
