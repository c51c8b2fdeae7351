"""Generalized forces and mass matrices of Kane's method, with their round-off scale.

Every generalized force here is a Kane sum (eq. 40.13),
``F_r = sum_i (V_r,i . R_i + Omega_r,i . T_i)``. Along with its value we carry its
*scale*: the same sum evaluated with the Euclidean norm of every factor — each dot
product replaced by ``|V_r,i| |R_i|`` (Cauchy-Schwarz), each cross product by the
product of the norms, each sum by the sum of the norms, down to the strip forces,
the joint offsets and the speeds (:mod:`uvms_pin.kane.partials`). Nothing can
cancel in it and it does not depend on the frame the vectors are written in.
Floating-point round-off in ``F_r``, in any order of evaluation and in any frame,
is a small multiple of ``eps * scale_r`` (normwise forward error analysis of sums
and products), so the scale is the yardstick against which the Pinocchio and Kane
results are compared per generalized speed (docs/kane.md,
:mod:`uvms_pin.kane.tolerance`). The mass matrix ``M_rs = -dF_r*/du_dot_s``
carries the same kind of scale, entry by entry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["GeneralizedForce", "MassMatrix"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class GeneralizedForce:
    """A generalized force and its round-off scale.

    Attributes:
        value: The force, shape (nv,) [N for u v w and prismatic joints, N m otherwise].
        scale: Its Kane sum evaluated with the norms of all factors, shape (nv,),
            same units, ``>= |value|``.
    """

    value: FloatArray
    scale: FloatArray

    @staticmethod
    def zero(nv: int) -> GeneralizedForce:
        """The zero force of a system with nv generalized speeds."""
        return GeneralizedForce(np.zeros(nv), np.zeros(nv))

    def __add__(self, other: GeneralizedForce) -> GeneralizedForce:
        return GeneralizedForce(self.value + other.value, self.scale + other.scale)

    def __neg__(self) -> GeneralizedForce:
        return GeneralizedForce(-self.value, self.scale.copy())


@dataclass(frozen=True)
class MassMatrix:
    """A mass matrix and its round-off scale.

    Attributes:
        value: ``M``, shape (nv, nv), symmetric [kg, kg m, kg m^2 by block].
        scale: Entrywise, the sum evaluated with the norms of its factors,
            ``sum_i m_i |V_r| |V_s| + |I_i| |Omega_r| |Omega_s|`` plus the added-mass
            ``[|V_r|, |Omega_r|] N_A,i [|V_s|, |Omega_s|]^T`` with ``N_A`` the norms of
            M_A's 3x3 blocks; shape (nv, nv), ``>= |value|``.
    """

    value: FloatArray
    scale: FloatArray

    def __add__(self, other: MassMatrix) -> MassMatrix:
        return MassMatrix(self.value + other.value, self.scale + other.scale)
