<?xml version="1.0"?>
<!-- A burrowing robot: a 0.2 x 0.2 m pad (5 kg) standing on the sand is the anchor
     against which a prismatic ram (positive = down, 0.4 m stroke, 40 N, 0.2 m/s) drives
     a cone-tipped probe (0.3 kg, 35 cm long, radius 1.5 cm, 30-degree tip) down through
     it. At ram position 0 the tip is flush with the pad's bottom (z = -0.02 m).
     Written by robots/make_robots.py. -->
<robot name="burrower">
  <link name="rig">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0173333" ixy="0" ixz="0" iyy="0.0173333" iyz="0" izz="0.0333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.2 0.2 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.2 0.2 0.04"/></geometry>
    </collision>
  </link>
  <link name="probe">
    <inertial>
      <origin xyz="0 0 -0.175"/>
      <mass value="0.3"/>
      <inertia ixx="0.0031" ixy="0" ixz="0" iyy="0.0031" iyz="0" izz="3.4e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://burrower/cone_probe.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://burrower/cone_probe.stl"/></geometry>
    </collision>
  </link>
  <joint name="ram" type="prismatic">
    <parent link="rig"/>
    <child link="probe"/>
    <origin xyz="0 0 0.33"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.4" effort="40" velocity="0.2"/>
  </joint>
</robot>
