"""Shared models and files of the hostile-file tests (tests only)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

MESH_URDF = """<?xml version="1.0"?>
<robot name="meshy">
  <link name="base">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual><geometry><mesh filename="{mesh}"/></geometry></visual>
    <collision><geometry><box size="0.4 0.4 0.4"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <collision><origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.3"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""
"""A two-link model whose base is drawn from the mesh ``{mesh}``."""

SECRET = b"root:x:0:0:root:/root:/bin/bash -- a secret that must never reach a page"


def write_stl(path: Path) -> bytes:
    """Write a binary STL of one triangle at ``path`` and return its bytes."""
    header = b"uvms-pin robust test mesh".ljust(80, b" ")
    tri = np.array([0, 0, 1, 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0], dtype="<f4").tobytes()
    data = header + np.uint32(1).tobytes() + tri + b"\x00\x00"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return data


def still_trajectory(uvms, n: int = 3, duration: float = 1.0, meta: dict | None = None):
    """A trajectory of ``uvms`` at rest: n samples over ``duration`` [s]."""
    from uvms_pin.sim import Trajectory

    t = np.linspace(0.0, duration, n)
    q = np.tile(uvms.neutral(), (n, 1))
    zeros = np.zeros((n, uvms.nv))
    return Trajectory(t=t, q=q, v=zeros, a=zeros.copy(), tau=zeros.copy(),
                      forces={"total": zeros.copy()}, kinetic_energy=np.zeros(n),
                      potential_energy=np.zeros(n),
                      meta={"joint_names": list(uvms.joint_names), "nq": uvms.nq,
                            "nv": uvms.nv, **(meta or {})})
