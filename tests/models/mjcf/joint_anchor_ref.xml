<!--
  Covers: joint `pos` (the hinge axis passes through an anchor offset from the body origin, so the
  screw axis has a moment term not given by the body position), nonzero `ref` on hinges (degrees)
  and on a slide (metres), and a slide joint with a `pos` (which does not matter for a slide).
  q is MuJoCo's qpos: the body moves by qpos - ref from the pose as written. End-effector: `ee`.
-->
<mujoco model="joint_anchor_ref">
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <joint name="h1" axis="0 0 1" pos="0.05 -0.03 0" range="-150 150" ref="20"/>
      <geom type="sphere" size="0.03"/>
      <body name="l2" pos="0.2 0 0.1" euler="0 0 30">
        <joint name="h2" axis="0 1 0" pos="-0.1 0 0.04" range="-100 100" ref="-45"/>
        <geom type="sphere" size="0.03"/>
        <body name="l3" pos="0.2 0 0">
          <joint name="s3" type="slide" axis="1 0 0" pos="0.3 0.3 0.3" range="-0.1 0.3" ref="0.05"/>
          <geom type="sphere" size="0.03"/>
          <body name="ee" pos="0.1 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
