<!--
  Covers several joints in ONE body (applied in file order, each about its own anchor: a
  2-DOF gimbal of two hinges, and a hinge + slide pair), and slide joints in general. Degrees.
  End-effector: body `tool`.
-->
<mujoco model="multi_joint_body">
  <worldbody>
    <body name="gimbal" pos="0 0 0.2" euler="0 0 20">
      <joint name="yaw" type="hinge" axis="0 0 1" range="-170 170"/>
      <joint name="pitch" type="hinge" axis="0 1 0" pos="0 0 0.05" range="-80 80"/>
      <geom type="sphere" size="0.04"/>
      <body name="carriage" pos="0.2 0 0" euler="0 -30 0">
        <joint name="lift" type="slide" axis="0 0 1" range="-0.1 0.1"/>
        <joint name="roll" type="hinge" axis="1 0 0" pos="0.02 0 0" range="-120 120"/>
        <geom type="box" size="0.03 0.03 0.03"/>
        <body name="tool" pos="0.1 0.02 0" euler="0 90 0">
          <joint name="extend" type="slide" axis="0 0 1" range="0 0.2"/>
          <geom type="sphere" size="0.02"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
