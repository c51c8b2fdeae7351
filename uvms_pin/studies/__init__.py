"""Studies built on the library: each a package (its configuration, runs, searches, report).

* :mod:`~uvms_pin.studies.volume_ratio`: the paper's volume-ratio study (``uvms paper``);
* :mod:`~uvms_pin.studies.sensitivity`: the critical ratio against the paper's unstated
  assumptions (part of ``uvms paper``);
* :mod:`~uvms_pin.studies.mechanism`, :mod:`~uvms_pin.studies.switching`,
  :mod:`~uvms_pin.studies.inertia_scaling`: why the vehicle capsizes (``python
  sims/mechanism.py``);
* :mod:`~uvms_pin.studies.plan`: a reach planned with Crocoddyl, closed by MPC
  (``uvms plan``);
* :mod:`~uvms_pin.studies.replay`: recorded pool trials replayed on a model
  (``uvms replay``);
* :mod:`~uvms_pin.studies.mesh_primitives`: mesh volumes against the primitives'
  (``python sims/mesh_primitives.py``);
* :mod:`~uvms_pin.studies.locks`: the ``locked_joints`` option checked, and the line
  that names the locked joints (``plan``, ``replay``).

No study has physics of its own, and none imports :mod:`uvms_pin.cli`: the commands
(:mod:`uvms_pin.cli.paper`, :mod:`~uvms_pin.cli.plan`, :mod:`~uvms_pin.cli.replay`) parse
the options and call the studies; ``sims/`` holds runnable scripts over both.
"""
