<!--
  Covers: a <site> as the end-effector (in a child body without joints, with its own pos and
  orientation), a joint with limited="false" despite a written range (unlimited), and a joint with
  range="0 0" (unlimited under MuJoCo's autolimits). Degrees. End-effector: site `tcp`.
-->
<mujoco model="site_ee">
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <joint name="a1" axis="0 0 1" limited="false" range="-30 30"/>
      <geom type="sphere" size="0.03"/>
      <body name="l2" pos="0 0 0.25" euler="90 0 0">
        <joint name="a2" axis="0 0 1" range="0 0"/>
        <geom type="sphere" size="0.03"/>
        <body name="l3" pos="0.2 0 0">
          <joint name="a3" axis="0 1 0" range="-90 90"/>
          <geom type="sphere" size="0.03"/>
          <body name="hand" pos="0.05 0 0" euler="0 0 -45">
            <geom type="box" size="0.02 0.04 0.01"/>
            <site name="tcp" pos="0.03 0.01 0.02" euler="0 90 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
