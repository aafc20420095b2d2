<?xml version="1.0"?>
<!-- BAD: revolute joint j2 has no <limit> (urdf-rs would read it as [0, 0], a locked joint). -->
<robot name="revolute_no_limit">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <origin xyz="0 0 0.3"/>
    <parent link="l1"/>
    <child link="l2"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
