"""The development fleet of tests/data/fleet: its vehicles, their packages, a loader.

Shared by tests/readers/test_fleet_as_shipped.py and the docs' number checks
(docs/vehicles.md).
"""

from __future__ import annotations

import warnings
from pathlib import Path

from uvms_pin import UVMS
from uvms_pin.errors import UVMSWarning

FLEET = Path(__file__).resolve().parent / "data" / "fleet"

PACKAGES = {
    "uuv_descriptions": "uuv_simulator/uuv_descriptions",
    "uuv_gazebo_ros_plugins": "uuv_simulator/uuv_gazebo_plugins/uuv_gazebo_ros_plugins",
    "uuv_sensor_ros_plugins": "uuv_simulator/uuv_sensor_plugins/uuv_sensor_ros_plugins",
    "eca_a9_description": "eca_a9/eca_a9_description",
    "lauv_description": "lauv_gazebo/lauv_description",
    "dave_snippets": "dave/urdf/dave_snippets",
    "smilodon_description": "dave/urdf/robots/smilodon_description",
    "caldus_description": "dave/urdf/robots/caldus_description",
}

VEHICLES = {
    "rexrov": "uuv_simulator/uuv_descriptions/robots/rexrov_default.xacro",
    "eca_a9": "eca_a9/eca_a9_description/robots/eca_a9_default.urdf.xacro",
    "lauv": "lauv_gazebo/lauv_description/robots/default.xacro",
    "smilodon": "dave/urdf/robots/smilodon_description/urdf/smilodon.xacro",
    "caldus": "dave/urdf/robots/caldus_description/urdf/caldus.xacro",
}

THRUSTERS = {"rexrov": 8, "eca_a9": 1, "lauv": 1, "smilodon": 6, "caldus": 7}
FINS = {"rexrov": 0, "eca_a9": 4, "lauv": 4, "smilodon": 0, "caldus": 0}


def package_arguments() -> list[str]:
    args = []
    for name, folder in PACKAGES.items():
        args += ["--package-path", f"{name}={FLEET / folder}"]
    return args


def load(vehicle: str) -> UVMS:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UVMSWarning)
        return UVMS.from_urdf(FLEET / VEHICLES[vehicle],
                              package_paths={k: FLEET / v for k, v in PACKAGES.items()})
