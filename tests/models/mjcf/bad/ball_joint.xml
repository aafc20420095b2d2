<!--
  BAD for trajopt (valid MJCF: MuJoCo loads it): the chain base > ee contains a ball joint, which a
  PoE chain of 1-DOF joints cannot represent. Chain::from_model(model, Some("ee")) must fail.
-->
<mujoco model="ball_joint">
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <joint name="j1" axis="0 0 1"/>
      <geom type="sphere" size="0.03"/>
      <body name="l2" pos="0 0 0.2">
        <joint name="wrist" type="ball"/>
        <geom type="sphere" size="0.03"/>
        <body name="ee" pos="0.1 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
