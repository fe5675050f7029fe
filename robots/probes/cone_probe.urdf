<?xml version="1.0"?>
<!-- The paper's cone on a vertical slide (positive = down) 10 cm below a rig:
     lower it at constant speed to measure F(z).
     Written by robots/make_robots.py. -->
<robot name="cone_probe">
  <link name="rig">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000866667" ixy="0" ixz="0" iyy="0.000866667" iyz="0" izz="0.00166667"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.1 0.1 0.02"/></geometry>
    </collision>
  </link>
  <link name="probe">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://probes/cone_30.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><mesh filename="package://probes/cone_30.stl"/></geometry>
    </collision>
  </link>
  <joint name="lower" type="prismatic">
    <parent link="rig"/>
    <child link="probe"/>
    <origin xyz="0 0 -0.1"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.3" effort="200" velocity="0.1"/>
  </joint>
</robot>
