<?xml version="1.0"?>
<!-- Test model of the damping law and lumped loads (docs/urdf.md): a vehicle with
     BlueROV2's diagonal damping (the values of issue 14) plus linear cross terms
     (no forward-speed term: it is not dissipative, see tests/dynamics/test_damping.py),
     an arm link with a full quadratic matrix and strips
     (explicit C_D), a link with lumped loads, and a fixed sensor link that is only
     a lumped load. -->
<robot name="damped">
  <link name="vehicle">
    <inertial><origin xyz="0.01 0 -0.03"/><mass value="11.5"/>
      <inertia ixx="0.16" ixy="0" ixz="0" iyy="0.16" iyz="0" izz="0.16"/></inertial>
    <collision><geometry><box size="0.46 0.34 0.26"/></geometry></collision>
    <hydrodynamics>
      <volume value="0.0112"/>
      <center_of_buoyancy xyz="0 0 0.02"/>
      <linear_damping value="4.03 0.3 0 0 0 0.1
                             0.3 6.22 0 0 0 0
                             0 0 5.18 0 0 0
                             0 0 0 0.07 0 0
                             0 0 0 0 0.07 0
                             0.1 0 0 0 0 0.07"/>
      <quadratic_damping value="18.18 21.66 36.99 1.55 1.55 1.55"/>
      <lumped name="ballast" mass="0.8" volume="0" xyz="0 0 -0.1"/>
      <lumped name="foam" mass="0.05" volume="0.002" xyz="0.1 0 0.12"/>
    </hydrodynamics>
  </link>
  <link name="upper">
    <inertial><origin xyz="0.12 0 0"/><mass value="0.9"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
    <collision><origin xyz="0.12 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.24"/></geometry></collision>
    <hydrodynamics>
      <drag coefficient="1.1"/>
      <quadratic_damping value="3.0 0.2 0 0 0 0
                                -0.2 3.0 0.1 0 0 0
                                0 0 3.0 0 0 0
                                0 0 0 0.02 0 0
                                0 0 0 0 0.05 0.01
                                0 0 0 0 0 0.05"/>
    </hydrodynamics>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.1 0 0"/><mass value="0.6"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <collision><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.025" length="0.2"/></geometry></collision>
    <hydrodynamics>
      <lumped name="gripper_weight" mass="0.4" volume="0.0001" xyz="0.2 0.01 0"/>
    </hydrodynamics>
  </link>
  <link name="dvl">
    <hydrodynamics>
      <lumped name="dvl" mass="0.3" volume="0.0004" xyz="0 0 -0.02"/>
    </hydrodynamics>
  </link>
  <joint name="shoulder" type="revolute"><parent link="vehicle"/><child link="upper"/>
    <origin xyz="0.25 0 -0.05" rpy="0 0.2 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.24 0 0" rpy="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="dvl_mount" type="fixed"><parent link="vehicle"/><child link="dvl"/>
    <origin xyz="-0.1 0.05 -0.13" rpy="0 0 0.4"/></joint>
</robot>
