<?xml version="1.0"?>
<!-- A small quadruped: a 0.3 x 0.16 x 0.06 m body (1.6 kg), four legs of a hip and a knee
     pitching about y, thighs 10 cm, shanks capsules of radius 2 cm (rounded feet, 12 cm
     from knee to sole). 2.32 kg in ahl.
     Written by robots/make_robots.py. -->
<robot name="quadruped">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00389333" ixy="0" ixz="0" iyy="0.01248" iyz="0" izz="0.0154133"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.3 0.16 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.3 0.16 0.06"/></geometry>
    </collision>
  </link>
  <link name="thigh_lf">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.1"/>
      <inertia ixx="8.7e-05" ixy="0" ixz="0" iyy="8.7e-05" iyz="0" izz="7.2e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.012" length="0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.012" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="hip_lf" type="revolute">
    <parent link="base"/>
    <child link="thigh_lf"/>
    <origin xyz="0.12 0.1 -0.03"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="6" velocity="10"/>
  </joint>
  <link name="shank_lf">
    <inertial>
      <origin xyz="0 0 -0.06"/>
      <mass value="0.08"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="1.6e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06"/>
      <geometry><capsule radius="0.02" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06"/>
      <geometry><capsule radius="0.02" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="knee_lf" type="revolute">
    <parent link="thigh_lf"/>
    <child link="shank_lf"/>
    <origin xyz="0 0 -0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="4" velocity="10"/>
  </joint>
  <link name="thigh_rf">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.1"/>
      <inertia ixx="8.7e-05" ixy="0" ixz="0" iyy="8.7e-05" iyz="0" izz="7.2e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.012" length="0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.012" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="hip_rf" type="revolute">
    <parent link="base"/>
    <child link="thigh_rf"/>
    <origin xyz="0.12 -0.1 -0.03"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="6" velocity="10"/>
  </joint>
  <link name="shank_rf">
    <inertial>
      <origin xyz="0 0 -0.06"/>
      <mass value="0.08"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="1.6e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06"/>
      <geometry><capsule radius="0.02" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06"/>
      <geometry><capsule radius="0.02" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="knee_rf" type="revolute">
    <parent link="thigh_rf"/>
    <child link="shank_rf"/>
    <origin xyz="0 0 -0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="4" velocity="10"/>
  </joint>
  <link name="thigh_lh">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.1"/>
      <inertia ixx="8.7e-05" ixy="0" ixz="0" iyy="8.7e-05" iyz="0" izz="7.2e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.012" length="0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.012" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="hip_lh" type="revolute">
    <parent link="base"/>
    <child link="thigh_lh"/>
    <origin xyz="-0.12 0.1 -0.03"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="6" velocity="10"/>
  </joint>
  <link name="shank_lh">
    <inertial>
      <origin xyz="0 0 -0.06"/>
      <mass value="0.08"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="1.6e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06"/>
      <geometry><capsule radius="0.02" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06"/>
      <geometry><capsule radius="0.02" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="knee_lh" type="revolute">
    <parent link="thigh_lh"/>
    <child link="shank_lh"/>
    <origin xyz="0 0 -0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="4" velocity="10"/>
  </joint>
  <link name="thigh_rh">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.1"/>
      <inertia ixx="8.7e-05" ixy="0" ixz="0" iyy="8.7e-05" iyz="0" izz="7.2e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.012" length="0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.012" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="hip_rh" type="revolute">
    <parent link="base"/>
    <child link="thigh_rh"/>
    <origin xyz="-0.12 -0.1 -0.03"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="6" velocity="10"/>
  </joint>
  <link name="shank_rh">
    <inertial>
      <origin xyz="0 0 -0.06"/>
      <mass value="0.08"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="1.6e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06"/>
      <geometry><capsule radius="0.02" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06"/>
      <geometry><capsule radius="0.02" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="knee_rh" type="revolute">
    <parent link="thigh_rh"/>
    <child link="shank_rh"/>
    <origin xyz="0 0 -0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="4" velocity="10"/>
  </joint>
</robot>
