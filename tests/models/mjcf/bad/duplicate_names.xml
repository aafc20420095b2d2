<!-- BAD: two bodies are called "link". -->
<mujoco model="duplicate_names">
  <worldbody>
    <body name="link" pos="0 0 0.1">
      <joint name="j1" axis="0 0 1"/>
      <geom type="sphere" size="0.03"/>
      <body name="link" pos="0 0 0.2">
        <joint name="j2" axis="0 1 0"/>
        <geom type="sphere" size="0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>
