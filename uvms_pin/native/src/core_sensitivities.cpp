// Core::replay_sensitivities (sensitivities.hpp), in its own translation unit so that it
// compiles in parallel with the rest.
#include <cmath>
#include <cstring>

#include "core.hpp"
#include "sensitivities.hpp"

namespace uvms {

namespace {

using RowCols = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>;

// Every column in [0, P) and every core of this core's model (its nv and joints).
bool directions_fit(const Core& self, const std::vector<Core*>& cores, const InInts& core_columns,
                    const InInts& root_columns, std::ptrdiff_t P) {
  if (static_cast<std::ptrdiff_t>(cores.size()) != core_columns.dim(0)) return false;
  for (const Core* c : cores)
    if (c == nullptr || c->nv() != self.nv() || c->nq() != self.nq() ||
        c->njoints() != self.njoints() ||
        static_cast<int>(c->hydro().joints.size()) != self.njoints())
      return false;
  for (const InInts* cols : {&core_columns, &root_columns})
    for (std::ptrdiff_t k = 0; k < cols->dim(0); ++k)
      if (cols->data[k] < 0 || cols->data[k] >= P) return false;
  return true;
}

}  // namespace

Core::Recording Core::replay_sensitivities(Out q, Out v, Out S, double h, long n_steps,
                                           In thrust, In times, In points, double max_speed,
                                           In coefficients, std::vector<Core*> cores,
                                           InInts core_columns, In root_inertias,
                                           InInts root_columns, long every, Out Qs, Out Vs,
                                           Out DQ, Out DV) {
  const std::ptrdiff_t P = S.dim(1), cap = Qs.dim(0), nr = root_columns.dim(0);
  JointMotion motion;
  UVMS_CHECK_ARGUMENT_SIZES(
      every >= 1 && n_steps >= 0 && std::isfinite(h) && h > 0.0 && q.is({nq()}) &&
      v.is({nv()}) && S.is({12, -1}) && thrust.is({6}) && read_motion(times, points, motion) &&
      !motion.empty() && coefficients.is({StepDerivatives::kCoefficients}) &&
      core_columns.is({-1}) && root_columns.is({-1}) && root_inertias.is({nr, 6, 6}) &&
      Qs.is({-1, nq()}) && Vs.is({cap, nv()}) && DQ.is({cap, 6, P}) && DV.is({cap, 6, P}) &&
      directions_fit(*this, cores, core_columns, root_columns, P));
  std::vector<DirectionConstants> directions(cores.size());
  for (std::size_t k = 0; k < cores.size(); ++k) {
    directions[k].hm = &cores[k]->hydro();
    directions[k].joints = joints_with_constants(cores[k]->hydro());
    directions[k].column = static_cast<int>(core_columns.data[k]);
  }
  std::vector<RootInertiaChange> roots(static_cast<std::size_t>(nr));
  for (std::ptrdiff_t k = 0; k < nr; ++k) {
    roots[k].dI = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(
        root_inertias.data + 36 * k);
    roots[k].column = static_cast<int>(root_columns.data[k]);
  }
  Lease ws(*this);
  ReplaySensitivities run(model_, hm_, *ws, motion, thrust.data, directions, roots,
                          coefficients.data, static_cast<int>(P));
  Eigen::Map<RowCols> S_q(S.data, 6, P), S_v(S.data + 6 * P, 6, P);
  run.Sq = S_q;
  run.Sv = S_v;
  long done = 0, recorded = 0;
  int status = kOK;
  for (long s = 0; s < n_steps; ++s) {
    done = s;
    status = run.step(q.data, v.data, s, h, max_speed);
    if (status != kOK) break;
    const long k = s + 1;
    if (k % every == 0 || k == n_steps) {
      if (recorded >= cap) {
        status = kBAD_ARRAY;
        break;
      }
      std::memcpy(Qs.data + recorded * nq(), q.data, sizeof(double) * nq());
      std::memcpy(Vs.data + recorded * nv(), v.data, sizeof(double) * nv());
      Eigen::Map<RowCols>(DQ.data + recorded * 6 * P, 6, P) = run.Sq;
      Eigen::Map<RowCols>(DV.data + recorded * 6 * P, 6, P) = run.Sv;
      ++recorded;
    }
  }
  if (status == kOK) done = n_steps;
  S_q = run.Sq;
  S_v = run.Sv;
  return {status, done, recorded};
}

}  // namespace uvms
