<!--
  Covers <include file>: this file includes include_wrist.xml (same folder) INSIDE a body; the
  included file's <mujoco> element is replaced by its children. The included part is read with THIS
  file's compiler settings (radian) and defaults (class "wristjoint"). End-effector: `gripper`
  (defined in the included file).
-->
<mujoco model="include_main">
  <compiler angle="radian"/>
  <default>
    <default class="wristjoint">
      <joint axis="1 0 0" range="-2 2"/>
    </default>
  </default>
  <worldbody>
    <body name="link1" pos="0 0 0.1">
      <joint name="base_yaw" axis="0 0 1" range="-3 3"/>
      <geom type="capsule" size="0.03" fromto="0 0 0 0 0 0.3"/>
      <body name="link2" pos="0 0 0.3" euler="0 0.5 0">
        <joint name="shoulder" axis="0 1 0" range="-1.5 1.5"/>
        <geom type="capsule" size="0.03" fromto="0 0 0 0.25 0 0"/>
        <include file="include_wrist.xml"/>
      </body>
    </body>
  </worldbody>
</mujoco>
