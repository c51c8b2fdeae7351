// The laws of laws.hpp instantiated with Eigen's AutoDiffScalar: the derivatives of
// each law's value by forward-mode automatic differentiation, next to its hand-written
// Jacobian, for tests/native/test_law_jacobians.py (bound as
// uvms_pin.native._core._law_jacobians). This is what makes the laws' scalar template
// real (docs/design.md, "The compiled core's scalar").
// Only the laws and their constants are included (no recursions, no Core): a light
// translation unit.
#include <array>
#include <utility>

#include <unsupported/Eigen/AutoDiff>

#include "array_view.hpp"
#include "laws.hpp"

namespace uvms {

namespace {

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;
using TA = Types<AD>;
using TD = Types<double>;

template <typename Matrix>
auto to_ad(const Matrix& m) {
  return m.template cast<AD>().eval();
}

// One joint's constants, and the strips and lines it reads, in AD.
struct JointInAD {
  HydroModel<AD> hm;
  JointHydro<AD> jh;
};

JointInAD joint_in_ad(const HydroModel<double>& hm, const JointHydro<double>& jh) {
  JointInAD out;
  const Strips<double>& s = hm.strips;
  Strips<AD>& a = out.hm.strips;
  for (const auto& [from, to] :
       {std::pair{&s.rx, &a.rx}, {&s.ry, &a.ry}, {&s.rz, &a.rz}, {&s.ex, &a.ex}, {&s.ey, &a.ey},
        {&s.ez, &a.ez}, {&s.mx, &a.mx}, {&s.my, &a.my}, {&s.mz, &a.mz}, {&s.alpha, &a.alpha},
        {&s.beta, &a.beta}, {&s.coef, &a.coef}, {&s.scale, &a.scale}})
    to->assign(from->begin(), from->end());
  for (const Line<double>& l : hm.lines)
    out.hm.lines.push_back(Line<AD>{to_ad(l.n), to_ad(l.cn), to_ad(l.an), to_ad(l.cn_moment),
                                    AD(l.h), AD(l.k), AD(l.scale)});
  out.jh.strip_begin = jh.strip_begin;
  out.jh.strip_end = jh.strip_end;
  out.jh.line_begin = jh.line_begin;
  out.jh.line_end = jh.line_end;
  out.jh.added_mass = to_ad(jh.added_mass);
  out.jh.buoyancy_moment = to_ad(jh.buoyancy_moment);
  out.jh.weight_moment = to_ad(jh.weight_moment);
  for (const DampingLaw<double>& d : jh.damping)
    out.jh.damping.push_back(DampingLaw<AD>{pinocchio::SE3Tpl<AD, 0>(to_ad(d.jMl.rotation()),
                                                                     to_ad(d.jMl.translation())),
                                            d.identity, to_ad(d.linear),
                                            to_ad(d.quadratic), to_ad(d.forward)});
  return out;
}

// x with the unit seeds of the first n derivative directions.
template <int N>
Eigen::Matrix<AD, N, 1> seeded(const double* x) {
  Eigen::Matrix<AD, N, 1> out;
  for (int k = 0; k < N; ++k) out[k] = AD(x[k], 6, k);
  return out;
}

template <typename Vector>
Eigen::Matrix<double, 6, Eigen::Dynamic> derivatives(const Vector& f, int columns) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> out(6, columns);
  for (int r = 0; r < 6; ++r) out.row(r) = f[r].derivatives().head(columns).transpose();
  return out;
}

}  // namespace

// At joint j, relative twist nu_r (6), current c_J (3) and up axis z_J (3) in J: the
// columns [d drag/d nu_r (6) | d b_A/d nu_r (6) | d b_A/d c_J (3) | d W_buoyancy/d xi (3)
// | d W_gravity/d xi (3)] (6 x 21, row-major), by hand into `hand`, by AD into `ad`.
int law_jacobians(const HydroModel<double>& hm, int j, In nu_r, In c_J, In z_J, Out hand,
                  Out ad) {
  UVMS_CHECK_ARGUMENT_SIZES(j >= 1 && j < static_cast<int>(hm.joints.size()) && nu_r.is({6}) &&
                            c_J.is({3}) && z_J.is({3}) && hand.is({6, 21}) && ad.is({6, 21}));
  const JointHydro<double>& jh = hm.joints[static_cast<std::size_t>(j)];
  const TD::Vec6 nu = Eigen::Map<const TD::Vec6>(nu_r.data);
  const TD::Vec3 c = Eigen::Map<const TD::Vec3>(c_J.data), z = Eigen::Map<const TD::Vec3>(z_J.data);
  Eigen::Matrix<double, 6, 21> H, A;
  TD::Mat6 d_nu;
  TD::Mat63 d_c;
  added_mass_bias_jacobians<double>(jh.added_mass, nu, c, d_nu, d_c);
  H << drag_jacobian(hm, jh, nu), d_nu, d_c,
      vertical_wrench_jacobian<double>(jh.buoyancy, jh.buoyancy_moment, z),
      vertical_wrench_jacobian<double>(-jh.weight, -jh.weight_moment, z);

  const JointInAD in = joint_in_ad(hm, jh);
  const TA::Vec6 nu_ad = seeded<6>(nu_r.data);
  const TA::Vec3 c_fixed = to_ad(c), c_ad = seeded<3>(c_J.data);
  const TA::Vec6 nu_fixed = to_ad(nu);
  const TA::Vec3 xi = seeded<3>(std::array<double, 3>{0.0, 0.0, 0.0}.data());
  const TA::Vec3 z_turned = to_ad(z) + to_ad(z).cross(xi);  // R_WJ exp([xi]_x), first order
  A.leftCols<6>() = derivatives(drag_wrench(in.hm, in.jh, nu_ad), 6);
  A.middleCols<6>(6) = derivatives(added_mass_bias<AD>(in.jh.added_mass, nu_ad, c_fixed), 6);
  A.middleCols<3>(12) = derivatives(added_mass_bias<AD>(in.jh.added_mass, nu_fixed, c_ad), 3);
  A.middleCols<3>(15) =
      derivatives(vertical_wrench<AD>(AD(jh.buoyancy), in.jh.buoyancy_moment, z_turned), 3);
  A.middleCols<3>(18) =
      derivatives(vertical_wrench<AD>(AD(-jh.weight), (-in.jh.weight_moment).eval(), z_turned), 3);
  Eigen::Map<Eigen::Matrix<double, 6, 21, Eigen::RowMajor>>(hand.data) = H;
  Eigen::Map<Eigen::Matrix<double, 6, 21, Eigen::RowMajor>>(ad.data) = A;
  return kOK;
}

}  // namespace uvms
