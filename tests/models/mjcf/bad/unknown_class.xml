<!-- BAD: joint j2 uses class "elbow", which no <default> defines. -->
<mujoco model="unknown_class">
  <default>
    <default class="shoulder">
      <joint axis="0 1 0"/>
    </default>
  </default>
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <joint name="j1" class="shoulder"/>
      <geom type="sphere" size="0.03"/>
      <body name="l2" pos="0 0 0.2">
        <joint name="j2" class="elbow"/>
        <geom type="sphere" size="0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>
