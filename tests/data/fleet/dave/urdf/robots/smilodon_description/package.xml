<?xml version="1.0"?>
<package format="2">
  <name>smilodon_description</name>
  <version>3.1.1</version>
  <description>The smilodon_description package</description>
  <author email="bbingham@nps.edu">Brian Bingham</author>
  <maintainer email="dtdavi1@nps.edu">dtd</maintainer>
  <license>Apache2</license>
  <author email="dtdavi1@nps.edu">dtd</author> -->
  <buildtool_depend>catkin</buildtool_depend>
  <export>
    <!-- Other tools can request additional information be placed here -->
  </export>
</package>
