<?xml version="1.0"?>
<!-- A planar two-link arm with the extras real URDFs carry: materials, a transmission,
     a ros2_control block and a gazebo tag. None of their <joint> elements is a joint. -->
<robot name="two_link_arm">
  <material name="grey">
    <texture/>
    <color rgba="0.5 0.5 0.5 1"/>
  </material>

  <link name="base">
    <visual>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="upper_arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="upper_arm">
    <inertial>
      <origin xyz="0.25 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
    <collision>
      <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.04" length="0.5"/></geometry>
    </collision>
  </link>

  <joint name="elbow" type="revolute">
    <origin xyz="0.5 0 0"/>
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/>
  </joint>

  <link name="forearm"/>

  <joint name="tool_joint" type="fixed">
    <origin xyz="0.4 0 0"/>
    <parent link="forearm"/>
    <child link="tool"/>
  </joint>

  <link name="tool"/>

  <transmission name="shoulder_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="shoulder_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <ros2_control name="arm" type="system">
    <joint name="elbow">
      <command_interface name="position">
        <param name="min">-2</param>
        <param name="max">2</param>
      </command_interface>
    </joint>
  </ros2_control>

  <gazebo reference="forearm">
    <material>Gazebo/Grey</material>
  </gazebo>
</robot>
