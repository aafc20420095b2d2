<!--
  Covers: <compiler eulerseq="ZYX"> (all upper case: extrinsic, about the fixed parent axes
  Z, then Y, then X), euler in degrees (default unit). End-effector: body `tip`.
-->
<mujoco model="eulerseq_ZYX">
  <compiler eulerseq="ZYX"/>
  <worldbody>
    <body name="a" pos="0 0 0.12" euler="30 -60 90">
      <joint name="ja" axis="0 0 1" range="-170 170"/>
      <geom type="sphere" size="0.03"/>
      <body name="b" pos="0 0.2 0.05" euler="70 25 -65">
        <joint name="jb" axis="1 0 0" range="-110 110"/>
        <geom type="sphere" size="0.03"/>
        <body name="c" pos="0.1 0.1 0.1" euler="-140 55 15">
          <joint name="jc" axis="0 1 0" range="-90 90"/>
          <geom type="sphere" size="0.03"/>
          <body name="tip" pos="0 0 0.07" euler="10 20 30"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
