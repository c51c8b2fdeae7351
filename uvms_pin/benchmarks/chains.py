"""Generated test models: a box vehicle carrying a serial chain of cylinder links."""

from __future__ import annotations

__all__ = ["chain_urdf"]


def chain_urdf(n_links: int, *, length: float = 0.2, radius: float = 0.03,
               mass: float = 0.5) -> str:
    """URDF of a 0.6 x 0.4 x 0.3 m, 40 kg vehicle with ``n_links`` cylinders in a chain.

    Joint axes alternate z, y, x so that the chain is not planar; each link is a
    cylinder along its x axis from the joint origin.
    """
    ixx = mass * radius * radius / 2
    iyy = mass * (3 * radius * radius + length * length) / 12
    parts = [
        f'<?xml version="1.0"?>\n<robot name="chain{n_links}">',
        '<link name="vehicle"><inertial><mass value="40"/><inertia ixx="0.8" ixy="0" ixz="0" '
        'iyy="1.5" iyz="0" izz="1.7"/></inertial><collision><geometry>'
        '<box size="0.6 0.4 0.3"/></geometry></collision></link>',
    ]
    parent = "vehicle"
    axes = ("0 0 1", "0 1 0", "1 0 0")
    for i in range(n_links):
        name = f"link{i + 1}"
        parts.append(
            f'<link name="{name}"><inertial><origin xyz="{length / 2} 0 0"/>'
            f'<mass value="{mass}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" '
            f'izz="{iyy}"/></inertial><collision><origin xyz="{length / 2} 0 0" '
            f'rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="{radius}" '
            f'length="{length}"/></geometry></collision></link>')
        xyz = "0.3 0 -0.1" if i == 0 else f"{length} 0 0"
        parts.append(
            f'<joint name="j{i + 1}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{name}"/><origin xyz="{xyz}"/><axis xyz="{axes[i % 3]}"/>'
            '<limit lower="-2" upper="2" effort="100" velocity="2"/></joint>')
        parent = name
    parts.append("</robot>")
    return "\n".join(parts) + "\n"
