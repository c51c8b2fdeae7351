<?xml version="1.0"?>
<!-- Test model of tests/identify: a 22 kg box vehicle with a two-link arm, every value
     in the project's <hydrodynamics> extension (docs/urdf.md). Made up for the
     identification's synthetic recovery (a second model besides the bundled one). -->
<robot name="rov2">
  <link name="hull">
    <inertial>
      <origin xyz="0.01 0 -0.03" rpy="0 0 0"/>
      <mass value="22.0"/>
      <inertia ixx="0.35" ixy="0" ixz="0" iyy="0.6" iyz="0" izz="0.7"/>
    </inertial>
    <collision><geometry><box size="0.6 0.4 0.3"/></geometry></collision>
    <hydrodynamics>
      <volume value="0.0217"/>
      <center_of_buoyancy xyz="0.005 0 0.03"/>
      <added_mass>
        8 0 0 0 0 0
        0 18 0 0 0 0
        0 0 22 0 0 0
        0 0 0 0.3 0 0
        0 0 0 0 0.45 0
        0 0 0 0 0 0.4
      </added_mass>
      <linear_damping value="6 9 8 0.4 0.5 0.3"/>
      <quadratic_damping value="25 30 45 2.5 3 2"/>
    </hydrodynamics>
  </link>
  <link name="upper">
    <inertial><origin xyz="0.12 0 0"/><mass value="0.9"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.005"/></inertial>
    <collision><origin xyz="0.12 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.24"/></geometry></collision>
    <hydrodynamics><drag coefficient="1.1"/><volume value="0.00055"/>
      <center_of_buoyancy xyz="0.12 0 0"/></hydrodynamics>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.1 0 0"/><mass value="0.6"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/></inertial>
    <collision><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.2"/></geometry></collision>
    <hydrodynamics><drag coefficient="1.2"/><volume value="0.00036"/>
      <center_of_buoyancy xyz="0.1 0 0"/></hydrodynamics>
  </link>
  <joint name="shoulder" type="revolute"><parent link="hull"/><child link="upper"/>
    <origin xyz="0.3 0 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="2"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.24 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="2"/></joint>
</robot>
