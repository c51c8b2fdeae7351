"""Small URDFs with UUV Simulator thruster and fin plugins, shared by the tests.

Written here from UUV Simulator's element names (ThrusterPlugin.cc, FinPlugin.cc,
LiftDragModel.cc at commit bfb40cb1); never read from /work/fleet.
"""

from __future__ import annotations

VEHICLE = ('<link name="base"><inertial><mass value="50"/>'
           '<inertia ixx="2" ixy="0" ixz="0" iyy="3" iyz="0" izz="3"/></inertial>'
           '<collision><geometry><box size="1.2 0.6 0.4"/></geometry></collision></link>')


def rotor(name: str, parent: str = "base", xyz: str = "0 0 0", rpy: str = "0 0 0",
          axis: str = "1 0 0", com: str = "0 0 0", kind: str = "continuous") -> str:
    """A 1 g rotor link of zero inertia on a joint ``<name>_joint`` (RexROV's layout)."""
    limit = '<limit lower="-3" upper="3" effort="0" velocity="0"/>' if kind == "revolute" else ""
    return (f'<link name="{name}"><inertial><origin xyz="{com}"/><mass value="0.001"/>'
            '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>'
            '<collision><geometry><cylinder radius="0.000001" length="0.000001"/></geometry>'
            '</collision></link>'
            f'<joint name="{name}_joint" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{name}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f'{limit}</joint>')


def fin_link(name: str, parent: str = "base", xyz: str = "0 0 0", rpy: str = "0 0 0",
             axis: str = "0 0 1", limits: str = "-1.4 1.4") -> str:
    """A massless fin link on a revolute joint ``<name>_joint``."""
    lo, hi = limits.split()
    return (f'<link name="{name}"/>'
            f'<joint name="{name}_joint" type="revolute"><parent link="{parent}"/>'
            f'<child link="{name}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f'<limit lower="{lo}" upper="{hi}" effort="0" velocity="0"/></joint>')


BASIC = "<conversion><type>Basic</type><rotorConstant>0.0002</rotorConstant></conversion>"
FIRST_ORDER = "<dynamics><type>FirstOrder</type><timeConstant>0.05</timeConstant></dynamics>"


def thruster_plugin(link: str, thruster_id: int, body: str = "",
                    dynamics: str = FIRST_ORDER, conversion: str = BASIC,
                    joint: str | None = None, filename: str = "libuuv_thruster_ros_plugin.so"
                    ) -> str:
    """A thruster plugin block; ``body`` holds the optional elements."""
    joint_elem = "" if joint == "" else f"<jointName>{joint or link + '_joint'}</jointName>"
    return (f'<gazebo><plugin name="{link}_model" filename="{filename}">'
            f"<linkName>{link}</linkName>{joint_elem}<thrusterID>{thruster_id}</thrusterID>"
            f"{dynamics}{conversion}{body}</plugin></gazebo>")


QUADRATIC = ("<liftdrag><type>Quadratic</type><lift_constant>9.8688</lift_constant>"
             "<drag_constant>6.513408</drag_constant></liftdrag>")
TWO_LINES = ("<liftdrag><type>TwoLines</type><area>0.04155</area>"
             "<fluid_density>1027.0</fluid_density><a0>0.0</a0>"
             "<alpha_stall>0.174533</alpha_stall><cla>13.98</cla><cla_stall>0.0</cla_stall>"
             "<cda>0.0</cda><cda_stall /></liftdrag>")
"""ECA A9's TwoLines block (its empty ``<cda_stall />`` included)."""


def fin_plugin(link: str, fin_id: int, liftdrag: str = QUADRATIC, body: str = "",
               filename: str = "libuuv_fin_ros_plugin.so") -> str:
    """A fin plugin block; ``body`` holds extra elements."""
    return (f'<gazebo><plugin name="{link}_model" filename="{filename}">'
            "<dynamics><type>FirstOrder</type><timeConstant>0.2</timeConstant></dynamics>"
            f"{liftdrag}<current_velocity_topic>current_velocity</current_velocity_topic>"
            f"<fin_id>{fin_id}</fin_id><link_name>{link}</link_name>"
            f"<joint_name>{link}_joint</joint_name>{body}</plugin></gazebo>")


def vehicle(*parts: str, name: str = "auv") -> str:
    """The vehicle link, then the parts."""
    return f'<?xml version="1.0"?>\n<robot name="{name}">{VEHICLE}' + "".join(parts) + "</robot>"
