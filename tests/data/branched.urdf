<?xml version="1.0"?>
<!-- Test model: a vehicle with two branched arms, rotated joint origins (rpy),
     an unaligned revolute axis, a prismatic joint, a continuous joint and a fixed
     joint carrying a mass (lumped by Pinocchio). -->
<robot name="branched">
  <link name="hull">
    <inertial><origin xyz="0 0 -0.03"/><mass value="55.0"/>
      <inertia ixx="2.0" ixy="0" ixz="0" iyy="3.1" iyz="0" izz="3.6"/></inertial>
    <collision><geometry><box size="0.8 0.5 0.35"/></geometry></collision>
  </link>
  <link name="sensor_pod">
    <inertial><origin xyz="0 0 0"/><mass value="2.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <collision><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="pod_mount" type="fixed"><parent link="hull"/><child link="sensor_pod"/>
    <origin xyz="0.2 0 0.22" rpy="0 0 0.3"/></joint>

  <!-- left arm -->
  <link name="left_1">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.8"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0008"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.04" length="0.1"/></geometry></collision>
  </link>
  <link name="left_2">
    <inertial><origin xyz="0.1 0 0"/><mass value="0.9"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/></inertial>
    <collision><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <link name="left_slider">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.4"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
    <collision><origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.02" length="0.1"/></geometry></collision>
  </link>
  <joint name="left_yaw" type="revolute"><parent link="hull"/><child link="left_1"/>
    <origin xyz="0.4 0.15 -0.17" rpy="0.4 0.2 -0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="80" velocity="2"/></joint>
  <joint name="left_pitch" type="revolute"><parent link="left_1"/><child link="left_2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.5"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-1.5" upper="1.5" effort="80" velocity="2"/></joint>
  <joint name="left_extend" type="prismatic"><parent link="left_2"/><child link="left_slider"/>
    <origin xyz="0.2 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.15" effort="200" velocity="0.3"/></joint>

  <!-- right arm -->
  <link name="right_1">
    <inertial><origin xyz="0.08 0 0"/><mass value="0.7"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0018"/></inertial>
    <collision><origin xyz="0.08 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.16"/></geometry></collision>
  </link>
  <link name="right_2">
    <inertial><origin xyz="0.06 0.01 0"/><mass value="0.5"/>
      <inertia ixx="0.0002" ixy="0.00001" ixz="0" iyy="0.0008" iyz="0" izz="0.0009"/></inertial>
    <collision><origin xyz="0.06 0 0"/><geometry><box size="0.12 0.04 0.04"/></geometry></collision>
  </link>
  <joint name="right_yaw" type="revolute"><parent link="hull"/><child link="right_1"/>
    <origin xyz="0.4 -0.15 -0.17" rpy="-0.3 0.1 0.6"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="80" velocity="2"/></joint>
  <joint name="right_roll" type="continuous"><parent link="right_1"/><child link="right_2"/>
    <origin xyz="0.16 0 0" rpy="0 0.7 0"/><axis xyz="1 0 0"/></joint>
</robot>
