"""Where the time of the compiled derivatives goes (docs/performance.md, issue 17).

The compiled core's methods called directly (no API layer), on the bundled UVMS with all
terms on and with every term off, min over 7 batches of 3000 calls [us]: the ABA, the
RNEA with its per-term forces, the CRBA, the inverse-dynamics derivatives (RNEA with the
per-joint state, the fluid's linearization, the tangent recursion) and the
forward-dynamics derivatives (those, the ABA, the CRBA and the Cholesky solves); then
Pinocchio's ``computeRNEADerivatives`` and ``computeABADerivatives`` on the same model.
Timings, not ratios of rows: a profile, not a target.

``python -m uvms_pin.benchmarks.derivative_parts``
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from uvms_pin import UVMS, HydroOptions


def best_us(fn: Callable[[], object], n: int = 3000, repeat: int = 7) -> float:
    """Smallest mean time of one call over ``repeat`` batches of ``n`` calls [us]."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t0) / n * 1e6)
    return float(best)


def parts(hydro: HydroOptions) -> dict[str, float]:
    """The timings of one option set [us]."""
    uvms = UVMS.from_urdf(hydro=hydro)
    rng = np.random.default_rng(0)
    q = uvms.neutral()
    q[7:] += 0.2
    v, a = 0.3 * rng.normal(size=uvms.nv), rng.normal(size=uvms.nv)
    nv, core = uvms.nv, uvms.core.core
    square = [np.empty((nv, nv)) for _ in range(3)]
    tau, Q, acc = np.empty(nv), np.empty((5, nv)), np.empty(nv)
    model = uvms.model
    data = model.createData()
    return {
        "ABA": best_us(lambda: core.forward(q, v, a, acc)),
        "RNEA with the per-term forces": best_us(lambda: core.terms(q, v, a, tau, Q)),
        "CRBA": best_us(lambda: core.mass_matrix(q, square[0], True, True)),
        "inverse-dynamics derivatives": best_us(
            lambda: core.inverse_derivatives(q, v, a, square[0], square[1])),
        "forward-dynamics derivatives": best_us(
            lambda: core.forward_derivatives(q, v, a, acc, *square)),
        "pin.computeRNEADerivatives": best_us(
            lambda: pin.computeRNEADerivatives(model, data, q, v, a)),
        "pin.computeABADerivatives": best_us(
            lambda: pin.computeABADerivatives(model, data, q, v, a)),
    }


def main() -> None:
    """Print the table."""
    table = {"all terms": parts(HydroOptions()), "rigid": parts(HydroOptions.rigid())}
    print(f"{'[us]':32s}" + "".join(f"{name:>12s}" for name in table))
    for row in table["all terms"]:
        print(f"{row:32s}" + "".join(f"{table[name][row]:12.2f}" for name in table))


if __name__ == "__main__":
    main()
