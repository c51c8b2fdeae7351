"""Bundled URDFs (installed as the package data ``uvms_pin.bundled_urdf``)."""
