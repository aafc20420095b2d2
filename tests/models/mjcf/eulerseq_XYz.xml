<!--
  Covers: <compiler eulerseq="XYz"> (mixed case; per MuJoCo's docs upper case = axis fixed in the
  parent frame (extrinsic), lower case = axis moving with the frame (intrinsic): X, then Y about
  the fixed axes, then z about the rotated frame's z), euler angles in degrees (no angle
  attribute). End-effector: body `tip`.
-->
<mujoco model="eulerseq_XYz">
  <compiler eulerseq="XYz"/>
  <worldbody>
    <body name="a" pos="0 0 0.1" euler="20 -35 50">
      <joint name="ja" axis="0 0 1" range="-150 150"/>
      <geom type="sphere" size="0.03"/>
      <body name="b" pos="0.2 0 0.1" euler="-70 10 120">
        <joint name="jb" axis="0 1 0" range="-100 100"/>
        <geom type="sphere" size="0.03"/>
        <body name="c" pos="0.15 0.05 0" euler="90 45 -30">
          <joint name="jc" axis="1 0 0" range="-120 60"/>
          <geom type="sphere" size="0.03"/>
          <body name="tip" pos="0.1 0 0" euler="5 15 25"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
