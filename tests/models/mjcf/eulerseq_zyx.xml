<!--
  Covers: <compiler eulerseq="zyx" angle="radian"> (all lower case: intrinsic z, then y', then x''),
  euler in radians. End-effector: body `tip`.
-->
<mujoco model="eulerseq_zyx">
  <compiler eulerseq="zyx" angle="radian"/>
  <worldbody>
    <body name="a" pos="0 0 0.12" euler="0.3 -0.6 0.9">
      <joint name="ja" axis="0 0 1" range="-3 3"/>
      <geom type="sphere" size="0.03"/>
      <body name="b" pos="0 0.2 0.05" euler="1.2 0.4 -1.1">
        <joint name="jb" axis="1 0 0" range="-2 2"/>
        <geom type="sphere" size="0.03"/>
        <body name="c" pos="0.1 0.1 0.1" euler="-2.5 1.0 0.25">
          <joint name="jc" axis="0 1 0" range="-1.5 1.5"/>
          <geom type="sphere" size="0.03"/>
          <body name="tip" pos="0 0 0.07" euler="0.1 0.2 0.3"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
