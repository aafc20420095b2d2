<?xml version="1.0"?>
<!-- A two-link arm without a single <inertial>: kinematics work, dynamics must name the link. -->
<robot name="no_inertials">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.1"/>
    <parent link="base"/>
    <child link="upper_arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
  </joint>
  <link name="upper_arm"/>
  <joint name="elbow" type="revolute">
    <origin xyz="0.5 0 0"/>
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
  </joint>
  <link name="forearm"/>
</robot>
