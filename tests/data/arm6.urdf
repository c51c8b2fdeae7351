<?xml version="1.0"?>
<!-- Test model: a 6-DOF arm of cylinders on a box vehicle (cross-validation suite). -->
<robot name="arm6">
  <link name="base">
    <inertial>
      <origin xyz="0.01 -0.02 -0.05" rpy="0 0 0"/>
      <mass value="40.0"/>
      <inertia ixx="1.6" ixy="0.02" ixz="-0.01" iyy="2.4" iyz="0.03" izz="2.9"/>
    </inertial>
    <collision>
      <geometry><box size="0.6 0.4 0.3"/></geometry>
    </collision>
    <hydrodynamics>
      <center_of_buoyancy xyz="0 0 0.02"/>
    </hydrodynamics>
  </link>
  <link name="l1">
    <inertial><origin xyz="0 0 0.06"/><mass value="1.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0015"/></inertial>
    <collision><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.05" length="0.12"/></geometry></collision>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><mass value="1.5"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.0012"/></inertial>
    <collision><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
  </link>
  <link name="l3">
    <inertial><origin xyz="0.12 0 0"/><mass value="1.0"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.005"/></inertial>
    <collision><origin xyz="0.12 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.035" length="0.24"/></geometry></collision>
  </link>
  <link name="l4">
    <inertial><origin xyz="0.04 0 0"/><mass value="0.5"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
    <collision><origin xyz="0.04 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.08"/></geometry></collision>
  </link>
  <link name="l5">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.4"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
    <collision><origin xyz="0.03 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.06"/></geometry></collision>
  </link>
  <link name="l6">
    <inertial><origin xyz="0.04 0.0 0.0"/><mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <collision><origin xyz="0.04 0 0"/><geometry><box size="0.08 0.05 0.03"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.3 0 -0.15" rpy="3.141592653589793 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="100" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.12"/><axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="100" velocity="2"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="100" velocity="2"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.24 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.0" upper="3.0" effort="50" velocity="2"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.08 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="2"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0.06 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.0" upper="3.0" effort="20" velocity="2"/></joint>
</robot>
