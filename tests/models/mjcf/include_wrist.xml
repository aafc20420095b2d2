<!--
  FRAGMENT, not a standalone model: included by include_main.xml inside body `link2`. Its angles
  are radians because include_main.xml says so; it uses include_main.xml's class "wristjoint".
-->
<mujoco>
  <body name="wrist" pos="0.25 0 0" euler="0 0 0.8">
    <joint name="wrist_roll" class="wristjoint"/>
    <geom type="sphere" size="0.025"/>
    <body name="gripper" pos="0.1 0 0" euler="0.3 0 0">
      <joint name="wrist_pitch" axis="0 1 0" range="-1 1"/>
      <geom type="box" size="0.02 0.03 0.01"/>
    </body>
  </body>
</mujoco>
