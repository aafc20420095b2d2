<!--
  Covers a branching body tree with two leaves below a common body (the end-effector MUST be named:
  `right_tip`), joints off the chain (`left_*`, kept at 0 in the fixtures), and a second root body
  at worldbody level without joints. Degrees. End-effector: body `right_tip`.
-->
<mujoco model="branching">
  <worldbody>
    <body name="table" pos="1 0 0"/>
    <body name="torso" pos="0 0 0.5">
      <joint name="waist" axis="0 0 1" range="-170 170"/>
      <geom type="sphere" size="0.05"/>
      <body name="left_arm" pos="0 0.2 0" euler="-90 0 0">
        <joint name="left_shoulder" axis="0 1 0" range="-90 90"/>
        <geom type="sphere" size="0.03"/>
        <body name="left_tip" pos="0.2 0 0">
          <joint name="left_elbow" axis="0 1 0" range="-120 0"/>
          <geom type="sphere" size="0.02"/>
        </body>
      </body>
      <body name="right_arm" pos="0 -0.2 0" euler="90 0 0">
        <joint name="right_shoulder" axis="0 1 0" range="-90 90"/>
        <geom type="sphere" size="0.03"/>
        <body name="right_forearm" pos="0.2 0 0">
          <joint name="right_elbow" axis="0 1 0" range="0 120" ref="30"/>
          <geom type="sphere" size="0.03"/>
          <body name="right_tip" pos="0.15 0 0.02" euler="0 0 10"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
