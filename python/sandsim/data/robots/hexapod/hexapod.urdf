<?xml version="1.0"?>
<!-- An RHex-style hexapod: a 0.5 x 0.2 x 0.06 m body (4.4 kg) on six C-shaped legs
     (0.1 kg each) that turn continuously about hips on the body's sides (y axis).
     A leg hangs down at angle 0; a positive turn sweeps its tip backwards.
     Written by robots/make_robots.py. -->
<robot name="hexapod">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="4.4"/>
      <inertia ixx="0.0159867" ixy="0" ixz="0" iyy="0.0929867" iyz="0" izz="0.106333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.5 0.2 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.5 0.2 0.06"/></geometry>
    </collision>
  </link>
  <link name="leg_lf">
    <inertial>
      <origin xyz="-0.0509296 0 -0.08"/>
      <mass value="0.1"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00064" iyz="0" izz="0.00032"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </collision>
  </link>
  <joint name="hip_lf" type="continuous">
    <parent link="base"/>
    <child link="leg_lf"/>
    <origin xyz="0.2 0.125 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="15" velocity="12"/>
  </joint>
  <link name="leg_lm">
    <inertial>
      <origin xyz="-0.0509296 0 -0.08"/>
      <mass value="0.1"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00064" iyz="0" izz="0.00032"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </collision>
  </link>
  <joint name="hip_lm" type="continuous">
    <parent link="base"/>
    <child link="leg_lm"/>
    <origin xyz="0 0.125 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="15" velocity="12"/>
  </joint>
  <link name="leg_lh">
    <inertial>
      <origin xyz="-0.0509296 0 -0.08"/>
      <mass value="0.1"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00064" iyz="0" izz="0.00032"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </collision>
  </link>
  <joint name="hip_lh" type="continuous">
    <parent link="base"/>
    <child link="leg_lh"/>
    <origin xyz="-0.2 0.125 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="15" velocity="12"/>
  </joint>
  <link name="leg_rf">
    <inertial>
      <origin xyz="-0.0509296 0 -0.08"/>
      <mass value="0.1"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00064" iyz="0" izz="0.00032"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </collision>
  </link>
  <joint name="hip_rf" type="continuous">
    <parent link="base"/>
    <child link="leg_rf"/>
    <origin xyz="0.2 -0.125 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="15" velocity="12"/>
  </joint>
  <link name="leg_rm">
    <inertial>
      <origin xyz="-0.0509296 0 -0.08"/>
      <mass value="0.1"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00064" iyz="0" izz="0.00032"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </collision>
  </link>
  <joint name="hip_rm" type="continuous">
    <parent link="base"/>
    <child link="leg_rm"/>
    <origin xyz="0 -0.125 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="15" velocity="12"/>
  </joint>
  <link name="leg_rh">
    <inertial>
      <origin xyz="-0.0509296 0 -0.08"/>
      <mass value="0.1"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00064" iyz="0" izz="0.00032"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://hexapod/c_leg.stl"/></geometry>
    </collision>
  </link>
  <joint name="hip_rh" type="continuous">
    <parent link="base"/>
    <child link="leg_rh"/>
    <origin xyz="-0.2 -0.125 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="15" velocity="12"/>
  </joint>
</robot>
