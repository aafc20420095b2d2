<!-- BAD: the XML ends in the middle of an element (unclosed tags). -->
<mujoco model="truncated">
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <joint name="j1" axis="0 0 1"/>
      <body name="l2" pos="0 0 0.2