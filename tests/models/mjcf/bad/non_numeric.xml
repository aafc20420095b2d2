<!-- BAD: joint j2's axis contains a word where a number must be. -->
<mujoco model="non_numeric">
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <joint name="j1" axis="0 0 1"/>
      <geom type="sphere" size="0.03"/>
      <body name="l2" pos="0 0 0.2">
        <joint name="j2" axis="0 one 0"/>
        <geom type="sphere" size="0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>
