<?xml version="1.0"?>
<!-- The 800 mm arena of arena.urdf with three obstacles inside, one of each kind the arena loader
     reads: a box and a cylinder (URDF primitives) and a mesh (a link named obstacle...). Each
     names its surface through its visual material; surfaces need reflectances in the
     calibration's ir_ray section for the ray fidelities. The minimal fidelity refuses this arena
     (its lookup sensors see only the wall circle); raycast refuses the mesh obstacle (kinematic
     motion knows upright boxes and cylinders only); dynamic simulates all of it. -->
<robot name="arena_800mm_with_obstacles">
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
  <link name="box_1">
    <visual>
      <origin xyz="-0.15 0.15 0.025" rpy="0 0 0.5235988"/>
      <geometry><box size="0.08 0.04 0.05"/></geometry>
      <material name="arena_wall"/>
    </visual>
    <collision>
      <origin xyz="-0.15 0.15 0.025" rpy="0 0 0.5235988"/>
      <geometry><box size="0.08 0.04 0.05"/></geometry>
    </collision>
  </link>
  <joint name="box_1_joint" type="fixed">
    <parent link="floor"/>
    <child link="box_1"/>
  </joint>
  <link name="post_1">
    <visual>
      <origin xyz="0.0 0.25 0.025"/>
      <geometry><cylinder radius="0.03" length="0.05"/></geometry>
      <material name="grey_panel"/>
    </visual>
    <collision>
      <origin xyz="0.0 0.25 0.025"/>
      <geometry><cylinder radius="0.03" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="post_1_joint" type="fixed">
    <parent link="floor"/>
    <child link="post_1"/>
  </joint>
  <link name="obstacle_prism">
    <visual>
      <origin xyz="-0.2 -0.15 0"/>
      <geometry><mesh filename="meshes/obstacle_prism.obj"/></geometry>
      <material name="arena_wall"/>
    </visual>
    <collision>
      <origin xyz="-0.2 -0.15 0"/>
      <geometry><mesh filename="meshes/obstacle_prism.obj"/></geometry>
    </collision>
  </link>
  <joint name="obstacle_prism_joint" type="fixed">
    <parent link="floor"/>
    <child link="obstacle_prism"/>
  </joint>
</robot>
