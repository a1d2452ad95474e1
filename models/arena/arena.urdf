<?xml version="1.0"?>
<!-- The foresight arena: a circular wall of 800 mm inner diameter, origin at its centre, z up.
     White wall (surface arena_wall) everywhere but a grey panel (surface grey_panel) spanning
     azimuths 200..260 deg counter-clockwise from +x (../../../shared/spec/epuck.md). Each wall
     link names its surface through its visual material; reflectances are calibration data. -->
<robot name="arena_800mm">
  <link name="floor"/>
  <link name="wall_white">
    <visual>
      <geometry><mesh filename="meshes/wall_white.obj"/></geometry>
      <material name="arena_wall"><color rgba="0.95 0.95 0.95 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="meshes/wall_white.obj"/></geometry>
    </collision>
  </link>
  <joint name="wall_white_joint" type="fixed">
    <parent link="floor"/>
    <child link="wall_white"/>
  </joint>
  <link name="wall_grey">
    <visual>
      <geometry><mesh filename="meshes/wall_grey.obj"/></geometry>
      <material name="grey_panel"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="meshes/wall_grey.obj"/></geometry>
    </collision>
  </link>
  <joint name="wall_grey_joint" type="fixed">
    <parent link="floor"/>
    <child link="wall_grey"/>
  </joint>
</robot>
