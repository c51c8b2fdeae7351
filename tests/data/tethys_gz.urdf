<?xml version="1.0"?>
<!--
  The MBARI Tethys LRAUV hull as gz-sim's examples describe it, written as a plain URDF
  with gz-sim's Hydrodynamics and Buoyancy systems in a <gazebo> block, for the tests
  of the gz-sim block reader (tests/urdf/test_gz_block.py).

  Source: gazebosim/gz-sim, commit 93bbf3ed (Apache License 2.0, Copyright (C) Open
  Source Robotics Foundation):
    * examples/worlds/auv_controls.sdf: the Hydrodynamics coefficients of base_link and
      the Buoyancy system's uniform_fluid_density 1000 kg/m^3;
    * tutorials/files/underwater_vehicles/my_lrauv/model.sdf: base_link mass 147.8671 kg,
      its inertia, and the buoyancy box 2 x 0.3 x 0.2464451666666667 m (volume chosen so
      that the hull is neutrally buoyant in fresh water of 1000 kg/m^3).
  The parameter values are facts copied with their source; no code is copied. Fins and
  propeller are left out.
-->
<robot name="tethys">
  <link name="base_link">
    <inertial>
      <mass value="147.8671"/>
      <origin xyz="0 0 0"/>
      <inertia ixx="3.0" ixy="0" ixz="0" iyy="41.980233" iyz="0" izz="41.980233"/>
    </inertial>
    <collision>
      <geometry><box size="2 0.3 0.2464451666666667"/></geometry>
    </collision>
  </link>
  <gazebo>
    <plugin filename="gz-sim-buoyancy-system" name="gz::sim::systems::Buoyancy">
      <uniform_fluid_density>1000</uniform_fluid_density>
    </plugin>
    <plugin filename="gz-sim-hydrodynamics-system" name="gz::sim::systems::Hydrodynamics">
      <link_name>base_link</link_name>
      <xDotU>-4.876161</xDotU>
      <yDotV>-126.324739</yDotV>
      <zDotW>-126.324739</zDotW>
      <kDotP>0</kDotP>
      <mDotQ>-33.46</mDotQ>
      <nDotR>-33.46</nDotR>
      <xUabsU>-6.2282</xUabsU>
      <xU>0</xU>
      <yVabsV>-601.27</yVabsV>
      <yV>0</yV>
      <zWabsW>-601.27</zWabsW>
      <zW>0</zW>
      <kPabsP>-0.1916</kPabsP>
      <kP>0</kP>
      <mQabsQ>-632.698957</mQabsQ>
      <mQ>0</mQ>
      <nRabsR>-632.698957</nRabsR>
      <nR>0</nR>
    </plugin>
  </gazebo>
</robot>
