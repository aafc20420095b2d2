<!-- BAD: body l2 has a NaN in its pos. -->
<mujoco model="nan_attribute">
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <joint name="j1" axis="0 0 1"/>
      <geom type="sphere" size="0.03"/>
      <body name="l2" pos="0 NaN 0.2">
        <joint name="j2" axis="0 1 0"/>
        <geom type="sphere" size="0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>
