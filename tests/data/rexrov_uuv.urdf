<?xml version="1.0"?>
<!--
  The RexROV of UUV Simulator, flattened from its xacro files into a plain URDF for the
  tests of the UUV Simulator block reader (tests/urdf/test_uuv_block.py).

  Source: uuvsimulator/uuv_simulator, commit bfb40cb1 (Apache License 2.0,
  Copyright (c) 2016 The UUV Simulator Authors):
    * uuv_descriptions/urdf/rexrov_base.xacro: mass 1862.87 kg (p.28 in Berg2012),
      the inertia, the four collision boxes;
    * uuv_descriptions/urdf/rexrov.gazebo.xacro: volume 1.83826 m^3, center of
      buoyancy 0 0 0.3 m, <box> 1.5 x 2.6 x 1.6 m, the Fossen model (added mass p.28,
      linear damping p.31, quadratic damping p.30 in Berg2012);
    * uuv_descriptions/robots/rexrov_default.xacro: the plugin element, fluid density
      1028 kg/m^3.
  The parameter values are facts copied with their source; no code is copied. The
  visual mesh, thrusters and sensors are left out; the namespace is "rexrov".
-->
<robot name="rexrov">
  <link name="rexrov/base_link">
    <inertial>
      <mass value="1862.87"/>
      <origin xyz="0 0 0"/>
      <inertia ixx="525.39" ixy="1.44" ixz="33.41" iyy="794.20" iyz="2.6" izz="691.23"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.75" rpy="0 0 0"/>
      <geometry><box size="2.56 1.50 0.10"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.60" rpy="0 0 0"/>
      <geometry><box size="2.56 1.50 0.40"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.20 0.70 -0.15" rpy="0 0 0"/>
      <geometry><box size="2.20 0.10 1.10"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.20 -0.70 -0.15" rpy="0 0 0"/>
      <geometry><box size="2.20 0.10 1.10"/></geometry>
    </collision>
  </link>
  <gazebo>
    <plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">
      <fluid_density>1028.0</fluid_density>
      <flow_velocity_topic>hydrodynamics/current_velocity</flow_velocity_topic>
      <debug>0</debug>
      <link name="rexrov/base_link">
        <neutrally_buoyant>0</neutrally_buoyant>
        <volume>1.83826</volume>
        <box>
          <width>1.5</width>
          <length>2.6</length>
          <height>1.6</height>
        </box>
        <center_of_buoyancy>0.0 0.0 0.3</center_of_buoyancy>
        <hydrodynamic_model>
          <type>fossen</type>
          <added_mass>
             779.79 -6.8773 -103.32  8.5426 -165.54 -7.8033
            -6.8773    1222   51.29  409.44 -5.8488  62.726
            -103.32   51.29  3659.9  6.1112 -386.42  10.774
             8.5426  409.44  6.1112   534.9 -10.027  21.019
            -165.54 -5.8488 -386.42 -10.027  842.69 -1.1162
            -7.8033  62.726  10.775  21.019 -1.1162  224.32
          </added_mass>
          <linear_damping>
            -74.82 -69.48 -728.4 -268.8 -309.77 -105
          </linear_damping>
          <quadratic_damping>
            -748.22 -992.53 -1821.01 -672 -774.44 -523.27
          </quadratic_damping>
        </hydrodynamic_model>
      </link>
    </plugin>
  </gazebo>
</robot>
