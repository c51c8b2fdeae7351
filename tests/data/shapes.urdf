<?xml version="1.0"?>
<!-- Test model: box, cylinder and sphere links offset from their joint frames,
     a link with two collision shapes, and explicit <hydrodynamics> overrides. -->
<robot name="shapes">
  <link name="body">
    <inertial><origin xyz="0.02 0 -0.04" rpy="0.1 0 0"/><mass value="30.0"/>
      <inertia ixx="0.9" ixy="0" ixz="0" iyy="1.4" iyz="0" izz="1.6"/></inertial>
    <collision><origin xyz="0.05 0 0" rpy="0 0 0.1"/><geometry><box size="0.6 0.35 0.25"/></geometry></collision>
    <hydrodynamics>
      <drag coefficient="0.9"/>
      <volume value="0.05"/>
      <center_of_buoyancy xyz="0.05 0 0.03"/>
    </hydrodynamics>
  </link>
  <link name="boxy">
    <inertial><origin xyz="0.1 0.02 0" rpy="0 0 0.2"/><mass value="1.1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
    <collision><origin xyz="0.1 0.02 -0.01" rpy="0.3 -0.2 0.5"/><geometry><box size="0.2 0.06 0.05"/></geometry></collision>
  </link>
  <link name="cyl">
    <inertial><origin xyz="0.0 0.08 0.0"/><mass value="0.9"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.002"/></inertial>
    <collision><origin xyz="0.01 0.08 0.0" rpy="1.5707963267948966 0 0.2"/><geometry><cylinder radius="0.03" length="0.16"/></geometry></collision>
  </link>
  <link name="ball">
    <inertial><origin xyz="0.05 0 0.01"/><mass value="0.6"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
    <collision><origin xyz="0.05 0 0.01"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.015" length="0.04"/></geometry></collision>
  </link>
  <link name="tool">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.03 0.03"/></geometry></collision>
    <hydrodynamics>
      <drag coefficient="1.3"/>
      <added_mass>
        0.05 0.0 0.0 0.0 0.0 0.0
        0.0 0.08 0.0 0.0 0.0 0.002
        0.0 0.0 0.08 0.0 -0.002 0.0
        0.0 0.0 0.0 0.0001 0.0 0.0
        0.0 0.0 -0.002 0.0 0.0002 0.0
        0.0 0.002 0.0 0.0 0.0 0.0002
      </added_mass>
    </hydrodynamics>
  </link>
  <joint name="j_box" type="revolute"><parent link="body"/><child link="boxy"/>
    <origin xyz="0.35 0 -0.1" rpy="0 0.3 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j_cyl" type="revolute"><parent link="boxy"/><child link="cyl"/>
    <origin xyz="0.2 0 0" rpy="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j_ball" type="revolute"><parent link="cyl"/><child link="ball"/>
    <origin xyz="0 0.16 0" rpy="0 0 -0.4"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j_tool" type="prismatic"><parent link="ball"/><child link="tool"/>
    <origin xyz="0.1 0 0"/><axis xyz="0.7071067811865476 0.7071067811865476 0"/>
    <limit lower="-0.05" upper="0.05" effort="50" velocity="0.2"/></joint>
</robot>
