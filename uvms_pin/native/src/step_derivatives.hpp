// Exact derivatives (A, B) of one RKMK4 step, x_next = f(x, tau) with x = (q, v) on
// the configuration manifold: the compiled port of uvms_pin/sim/step_derivatives.py
// (rkmk4_step_derivatives_reference, the specification; tests/derivatives compare the
// two to round-off). The chain rule through the four stages of the stepper's
// arithmetic (stepper.hpp):
//
//  * each stage's acceleration and its derivatives by Derivatives::forward (the
//    tangent recursion of the RNEA with the fluid, da/dx = -M^-1 dtau/dx);
//  * q0 (+) theta by Pinocchio's dIntegrate with respect to both arguments;
//  * the stage map Jr^-1(theta) w (Jlog6(exp6(theta)) on the vehicle's twist) by its
//    Bernoulli series Jr^-1 = sum_n c_n ad_theta^n, c_n = (-1)^n B_n / n! (B_n the
//    Bernoulli numbers, passed in exactly rounded by the Python layer), and the series
//    of its derivative d(Jr^-1 w)/d theta = -sum_j P_j ad_(y_j), y_j = ad^j w,
//    P_j = sum_m c_(j+1+m) ad^m, summed to the term count of the specification.
//
// D = [A | B] is (2 nv) x (3 nv), row-major: columns (dq, dv, dtau) of the step's
// start, rows (dq_next, dv_next) in the tangent space at the step's end.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <pinocchio/algorithm/joint-configuration.hpp>

#include "derivatives.hpp"

namespace uvms {

struct StepDerivatives {
  using Matrix = Eigen::MatrixXd;
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using VectorX = Eigen::VectorXd;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  static constexpr int kCoefficients = 64;  // c_0 .. c_63
  static constexpr double kMaxStageRotation = 2.0;  // [rad], MAX_STAGE_ROTATION

  // ad_theta = [[w^, v^], [0, w^]] of theta = [v; w].
  static Mat6 ad(const Vec6& t) { return pin::Motion(t).toActionMatrix(); }  // [t x]

  // The specification's term count (_terms): an N >= 3 after which both series' rest
  // is below round-off, 3 without rotation, at most 63.
  static int terms(const Vec6& theta, const Vec6& w) {
    const double r = std::sqrt(theta[3] * theta[3] + theta[4] * theta[4] + theta[5] * theta[5]);
    const int limit = kCoefficients - 1;
    if (r == 0.0) return 3;
    const double v_max = theta.head<3>().cwiseAbs().maxCoeff();
    const double size = 4.0 * (1.0 + v_max) * (1.0 + v_max) * (1.0 + w.cwiseAbs().maxCoeff());
    const double ratio = r / (2.0 * M_PI);
    const double n = 1.0 + std::log(0.25 * std::numeric_limits<double>::epsilon() /
                                    (size * limit * limit)) /
                               std::log(ratio);
    return std::min(limit, std::max(3, static_cast<int>(std::ceil(n))));
  }

  // (Jr^-1(theta), d(Jr^-1(theta) w)/d theta) with the coefficients c.
  static void series(const Vec6& theta, const Vec6& w, const double* c, Mat6& J, Mat6& D) {
    const Mat6 A = ad(theta);
    const int N = terms(theta, w);
    Mat6 powers[kCoefficients];
    powers[0].setIdentity();
    for (int n = 1; n <= N; ++n) powers[n].noalias() = A * powers[n - 1];
    J.setZero();
    for (int n = 0; n <= N; ++n) J += c[n] * powers[n];
    D.setZero();
    for (int j = 0; j < N; ++j) {
      Mat6 P = Mat6::Zero();
      for (int m = 0; j + 1 + m <= N && m < N; ++m) P += c[j + 1 + m] * powers[m];
      const Vec6 y = powers[j] * w;
      D.noalias() -= P * ad(y);
    }
  }

  // One step of size h from (q, v) with tau held: q_next, v_next and D (2 nv, 3 nv).
  static int rkmk4(const Model& model, const HydroModel<double>& hm, Workspace<double>& ws,
                   const double* q_data, const double* v_data, const double* tau, double h,
                   const double* c, double* q_next, double* v_next, double* D_data) {
    using Deriv = Derivatives<double>;
    const int nq = model.nq, nv = model.nv, width = 3 * nv;
    const Eigen::Map<const VectorX> q(q_data, nq), v(v_data, nv);
    Matrix d_v0 = Matrix::Zero(nv, width);
    d_v0.middleCols(nv, nv).setIdentity();
    RowMatrix Dq(nv, nv), Dv(nv, nv), Minv(nv, nv);
    Matrix J0(nv, nv), J1(nv, nv), d_qs(nv, width);
    VectorX q_s(nq);
    int status = kOK;
    // J0, J1 = d(q (+) theta)/dq, /dtheta: block-diagonal, and Pinocchio's dIntegrate
    // writes only the joints' blocks
    const auto jacobians = [&](const VectorX& theta) {
      J0.setZero();
      J1.setZero();
      pin::dIntegrate(model, q, theta, J1, pin::ARG1);
      pin::dIntegrate(model, q, theta, J0, pin::ARG0);
    };

    // acceleration at (q (+) theta, w) and its derivative (nv, width)
    const auto stage = [&](const VectorX& theta, const Matrix& d_theta, const VectorX& w,
                           const Matrix& d_w, VectorX& a, Matrix& da) {
      pin::integrate(model, q, theta, q_s);
      jacobians(theta);
      d_qs.noalias() = J1 * d_theta;
      d_qs.leftCols(nv) += J0;
      a.resize(nv);
      status = Deriv::forward(model, hm, ws, q_s.data(), w.data(), tau, a.data(), Dq.data(),
                              Dv.data(), Minv.data());
      if (status != kOK) return false;
      da.noalias() = Dq * d_qs;
      da.noalias() += Dv * d_w;
      da.rightCols(nv) += Minv;
      return true;
    };
    // h Jr^-1-mapped w and its derivative (only the free flyer's block is mapped)
    const auto rate = [&](const VectorX& theta, const Matrix& d_theta, const VectorX& w,
                          const Matrix& d_w, VectorX& out, Matrix& d_out) {
      const Vec6 th = theta.head<6>(), w6 = w.head<6>();
      if (!(th.tail<3>().norm() < kMaxStageRotation)) {
        status = kSTAGE_ROTATION;
        return false;
      }
      Mat6 J, Dth;
      series(th, w6, c, J, Dth);
      out = w;
      out.head<6>() = J * w6;
      d_out = d_w;
      d_out.topRows<6>() = Dth * d_theta.topRows<6>() + J * d_w.topRows<6>();
      out *= h;
      d_out *= h;
      return true;
    };

    const VectorX zeros = VectorX::Zero(nv);
    const Matrix zero_d = Matrix::Zero(nv, width);
    VectorX a1, a2, a3, a4, k1, k2, k3, k4, vs;
    Matrix da1, da2, da3, da4, dk1, dk2, dk3, dk4, dvs;
    if (!stage(zeros, zero_d, v, d_v0, a1, da1)) return status;
    k1 = h * v;
    dk1 = h * d_v0;
    vs = v + 0.5 * h * a1;
    dvs = d_v0 + 0.5 * h * da1;
    if (!stage(0.5 * k1, 0.5 * dk1, vs, dvs, a2, da2)) return status;
    if (!rate(0.5 * k1, 0.5 * dk1, vs, dvs, k2, dk2)) return status;
    vs = v + 0.5 * h * a2;
    dvs = d_v0 + 0.5 * h * da2;
    if (!stage(0.5 * k2, 0.5 * dk2, vs, dvs, a3, da3)) return status;
    if (!rate(0.5 * k2, 0.5 * dk2, vs, dvs, k3, dk3)) return status;
    vs = v + h * a3;
    dvs = d_v0 + h * da3;
    if (!stage(k3, dk3, vs, dvs, a4, da4)) return status;
    if (!rate(k3, dk3, vs, dvs, k4, dk4)) return status;
    const VectorX theta = (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    const Matrix d_theta = (dk1 + 2.0 * dk2 + 2.0 * dk3 + dk4) / 6.0;
    Eigen::Map<VectorX> qn(q_next, nq), vn(v_next, nv);
    pin::integrate(model, q, theta, qn);
    jacobians(theta);
    Eigen::Map<RowMatrix> D(D_data, 2 * nv, width);
    D.topRows(nv).noalias() = J1 * d_theta;
    D.topRows(nv).leftCols(nv) += J0;
    vn = v + h * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0;
    D.bottomRows(nv) = d_v0 + h * (da1 + 2.0 * da2 + 2.0 * da3 + da4) / 6.0;
    return D.allFinite() && qn.allFinite() && vn.allFinite() ? kOK : kNOT_FINITE;
  }
};

}  // namespace uvms
