"""Studies built on uvms-pin (installed as ``uvms_sims``)."""
