"""The Python specification of the compiled DifferentialActionModelUVMS (tests only).

The action model as Crocoddyl defines it, written with the UVMS's Python API: ``xout =
uvms.forward_dynamics(q, v, S(q) u + d)``, ``Fx = [da/dq, da/dv] + M^-1 dtau/dx`` from
``uvms.forward_dynamics_derivatives``, ``Fu = M^-1 S(q)``, and the costs of Crocoddyl on
the forward kinematics of Pinocchio's Python module; thrusters on the vehicle only (a
constant S, so dtau/dx = 0). The compiled model must give its numbers
(tests/control/test_crocoddyl.py).
"""

from __future__ import annotations

import crocoddyl
import numpy as np
import pinocchio as pin


class ReferenceActionModel(crocoddyl.DifferentialActionModelAbstract):
    def __init__(self, uvms, costs, actuation):
        assert actuation.constant, "the reference covers a constant S only"
        crocoddyl.DifferentialActionModelAbstract.__init__(self, costs.state, actuation.nu,
                                                           costs.nr)
        self.uvms, self.costs, self.S = uvms, costs, actuation.matrix()
        self.disturbance = np.zeros(uvms.nv)

    def calc(self, data, x, u=None):
        nq = self.uvms.nq
        q, v = x[:nq], x[nq:]
        model = self.state.pinocchio
        if u is None:
            pin.forwardKinematics(model, data.pinocchio, q, v)
            pin.updateGlobalPlacements(model, data.pinocchio)
            self.costs.calc(data.costs, x)
        else:
            data.tau = self.S @ u + self.disturbance
            data.xout = self.uvms.forward_dynamics(q, v, data.tau)
            pin.forwardKinematics(model, data.pinocchio, q, v, data.xout)
            pin.updateGlobalPlacements(model, data.pinocchio)
            self.costs.calc(data.costs, x, u)
        data.cost = data.costs.cost

    def calcDiff(self, data, x, u=None):  # noqa: N802
        nq = self.uvms.nq
        q, v = x[:nq], x[nq:]
        model = self.state.pinocchio
        if u is None:
            pin.computeForwardKinematicsDerivatives(model, data.pinocchio, q, v,
                                                    np.zeros(self.uvms.nv))
            self.costs.calcDiff(data.costs, x)
            return
        da_dq, da_dv, Minv = self.uvms.forward_dynamics_derivatives(q, v, data.tau)
        data.Fx = np.hstack([da_dq, da_dv])
        data.Fu = Minv @ self.S
        pin.computeForwardKinematicsDerivatives(model, data.pinocchio, q, v, data.xout)
        self.costs.calcDiff(data.costs, x, u)

    def createData(self):  # noqa: N802
        return ReferenceActionData(self)


class ReferenceActionData(crocoddyl.DifferentialActionDataAbstract):
    def __init__(self, model):
        crocoddyl.DifferentialActionDataAbstract.__init__(self, model)
        self.pinocchio = pin.Data(model.state.pinocchio)
        self.actuation = crocoddyl.ActuationModelFull(model.state).createData()
        self.multibody = crocoddyl.DataCollectorActMultibody(self.pinocchio, self.actuation)
        self.costs = model.costs.createData(self.multibody)
        self.costs.shareMemory(self)
        self.tau = np.zeros(model.state.nv)
