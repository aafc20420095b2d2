<?xml version="1.0"?>
<robot name="truncated">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
