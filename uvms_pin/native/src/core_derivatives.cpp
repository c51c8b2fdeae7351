// The derivative entries of Core (derivatives.hpp, step_derivatives.hpp), in their own
// translation unit so that the recursions' tangents compile in parallel with the rest.
#include <cmath>

#include "core.hpp"
#include "derivatives.hpp"
#include "step_derivatives.hpp"

namespace uvms {

using Deriv = Derivatives<double>;

// dtau/dq (tangent) and dtau/dv of the RNEA at (q, v, a), (nv, nv) each.
int Core::inverse_derivatives(In q, In v, In a, Out dtau_dq, Out dtau_dv) {
  UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && a.is({nv()}) &&
                            dtau_dq.is({nv(), nv()}) && dtau_dv.is({nv(), nv()}));
  Lease ws(*this);
  return Deriv::inverse(model_, hm_, *ws, q.data, v.data, a.data, dtau_dq.data, dtau_dv.data);
}

// d/dq (tangent) and d/dv of the applied fluid terms at (q, v, a), (kFluidTerms, nv, nv).
int Core::terms_derivatives(In q, In v, In a, Out dQ_dq, Out dQ_dv) {
  UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && a.is({nv()}) &&
                            dQ_dq.is({kFluidTerms, nv(), nv()}) &&
                            dQ_dv.is({kFluidTerms, nv(), nv()}));
  Lease ws(*this);
  return Deriv::terms(model_, hm_, *ws, q.data, v.data, a.data, dQ_dq.data, dQ_dv.data);
}

// a = ABA(q, v, tau), and da/dq (tangent), da/dv, da/dtau = M^-1, (nv, nv) each.
int Core::forward_derivatives(In q, In v, In tau, Out a, Out da_dq, Out da_dv, Out da_dtau) {
  UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && tau.is({nv()}) && a.is({nv()}) &&
                            da_dq.is({nv(), nv()}) && da_dv.is({nv(), nv()}) &&
                            da_dtau.is({nv(), nv()}));
  Lease ws(*this);
  return Deriv::forward(model_, hm_, *ws, q.data, v.data, tau.data, a.data, da_dq.data,
                        da_dv.data, da_dtau.data);
}

// One RKMK4 step of size h > 0 from (q, v) with tau held: q_next, v_next and
// D = [A | B] (2 nv, 3 nv), with the Bernoulli series' coefficients.
int Core::step_derivatives(In q, In v, In tau, double h, In coefficients, Out q_next,
                           Out v_next, Out D) {
  UVMS_CHECK_ARGUMENT_SIZES(q.is({nq()}) && v.is({nv()}) && tau.is({nv()}) &&
                            coefficients.is({StepDerivatives::kCoefficients}) &&
                            q_next.is({nq()}) && v_next.is({nv()}) &&
                            D.is({2 * nv(), 3 * nv()}) && std::isfinite(h) && h > 0.0);
  Lease ws(*this);
  return StepDerivatives::rkmk4(model_, hm_, *ws, q.data, v.data, tau.data, h,
                                coefficients.data, q_next.data, v_next.data, D.data);
}

}  // namespace uvms
