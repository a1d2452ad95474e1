<?xml version="1.0"?>
<!-- The e-puck for foresight. Frame: x forward, y left, z up; origin at the centre of the wheel
     axle on the floor (REP 103). Nominal geometry from ../../../shared/spec/epuck.md (published
     values: 70 mm body, 41 mm wheels 53 mm apart, IR poses of the Webots model, sensors 33 mm
     up). Response, noise and motor limits are not here: they are fitted data in calibration/. -->
<robot name="epuck">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.025"/>
      <mass value="0.15"/>
      <inertia ixx="5.7e-5" ixy="0" ixz="0" iyy="5.7e-5" iyz="0" izz="9.2e-5"/>
    </inertial>
    <visual>
      <geometry><mesh filename="meshes/body.obj"/></geometry>
      <material name="epuck_green"><color rgba="0.3 0.6 0.3 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="meshes/body.obj"/></geometry>
    </collision>
  </link>
  <link name="left_wheel">
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="5.3e-7" ixy="0" ixz="0" iyy="1.05e-6" iyz="0" izz="5.3e-7"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0205" length="0.003"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0205" length="0.003"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.0265 0.0205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_wheel">
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="5.3e-7" ixy="0" ixz="0" iyy="1.05e-6" iyz="0" izz="5.3e-7"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0205" length="0.003"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0205" length="0.003"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.0265 0.0205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="ir0"/>
  <joint name="ir0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ir0"/>
    <origin xyz="0.030 -0.010 0.033" rpy="0 0 -0.300197"/>
  </joint>
  <link name="ir1"/>
  <joint name="ir1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ir1"/>
    <origin xyz="0.022 -0.025 0.033" rpy="0 0 -0.801106"/>
  </joint>
  <link name="ir2"/>
  <joint name="ir2_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ir2"/>
    <origin xyz="0.000 -0.031 0.033" rpy="0 0 -1.570796"/>
  </joint>
  <link name="ir3"/>
  <joint name="ir3_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ir3"/>
    <origin xyz="-0.030 -0.015 0.033" rpy="0 0 -2.644174"/>
  </joint>
  <link name="ir4"/>
  <joint name="ir4_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ir4"/>
    <origin xyz="-0.030 0.015 0.033" rpy="0 0 2.638938"/>
  </joint>
  <link name="ir5"/>
  <joint name="ir5_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ir5"/>
    <origin xyz="0.000 0.031 0.033" rpy="0 0 1.570796"/>
  </joint>
  <link name="ir6"/>
  <joint name="ir6_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ir6"/>
    <origin xyz="0.022 0.025 0.033" rpy="0 0 0.799361"/>
  </joint>
  <link name="ir7"/>
  <joint name="ir7_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ir7"/>
    <origin xyz="0.030 0.010 0.033" rpy="0 0 0.298451"/>
  </joint>
</robot>
