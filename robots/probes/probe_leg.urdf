<?xml version="1.0"?>
<!-- A probe on a vertical prismatic joint: a base block and the foot pad of
     robots/probes/foot_pad.stl (a 24-gon puck), referenced as a ROS package
     path. The smallest robot sandsim loads; its tests check the URDF checks. -->
<robot name="probe_leg">
  <link name="base">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <collision>
      <geometry><box size="0.1 0.1 0.02"/></geometry>
    </collision>
  </link>
  <link name="foot">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://probes/foot_pad.stl"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://probes/foot_pad.stl"/></geometry>
    </collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.0" effort="50" velocity="0.5"/>
  </joint>
</robot>
