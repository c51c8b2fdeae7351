"""System identification: a vehicle's parameters from its logs, with exact sensitivities.

From recorded trials (read as ``uvms replay`` reads them) to a validated model:

* :mod:`~uvms_pin.identify.parameters`: the named physical parameters (unit, meaning,
  prior, bounds, the coordinate the fit moves);
* :mod:`~uvms_pin.identify.model_at`: the model at a set of values (the description
  rewritten, :mod:`uvms_pin.readers.write_back`) and the parameters' directions in the
  compiled core's constants;
* :mod:`~uvms_pin.identify.measurement` and :mod:`~uvms_pin.identify.trials`: the IMU's
  roll and pitch, the residuals against it and their derivatives;
* :mod:`~uvms_pin.identify.problem`: the stacked residuals and their exact Jacobian
  (:func:`uvms_pin.sim.sensitivities.replay_sensitivities`);
* :mod:`~uvms_pin.identify.fit`: scipy's trust-region least squares, identifiability,
  standard errors;
* :mod:`~uvms_pin.identify.run` and :mod:`~uvms_pin.identify.report`: the whole run and
  its files (``uvms identify``; docs/identification.md).
"""

from uvms_pin.identify.parameters import IdentifyError, ParameterSpec, Target, parameter_catalog
from uvms_pin.identify.run import IdentifyConfig, fold_split, run_identify

__all__ = ["IdentifyError", "ParameterSpec", "Target", "parameter_catalog", "IdentifyConfig",
           "run_identify", "fold_split"]
