<!--
  Covers: MuJoCo's DEFAULT angle unit (degree; there is no <compiler> tag): body `euler` and
  `axisangle` in degrees, hinge `range` and `ref` in degrees (converted to radians by the
  compiler), and a slide joint whose range (metres) must NOT be converted. End-effector: body `tool`.
-->
<mujoco model="degree_default">
  <worldbody>
    <body name="link1" pos="0 0 0.2">
      <joint name="j1" type="hinge" axis="0 0 1" range="-170 170"/>
      <geom type="capsule" size="0.03" fromto="0 0 0 0 0 0.2"/>
      <body name="link2" pos="0 0 0.2" euler="30 0 45">
        <joint name="j2" type="hinge" axis="0 1 0" range="-90 120" ref="15"/>
        <geom type="capsule" size="0.03" fromto="0 0 0 0.3 0 0"/>
        <body name="link3" pos="0.3 0 0" axisangle="0 1 0 90">
          <joint name="j3" type="slide" axis="1 0 0" range="-0.1 0.2"/>
          <geom type="box" size="0.02 0.02 0.02"/>
          <body name="link4" pos="0 0.05 0.1" axisangle="1 1 0 -60">
            <joint name="j4" type="hinge" axis="1 0 0" range="-45 45" ref="-30"/>
            <geom type="sphere" size="0.02"/>
            <body name="tool" pos="0.05 0 0.02" euler="0 0 90"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
