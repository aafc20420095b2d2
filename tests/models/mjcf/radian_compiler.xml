<!--
  Covers: <compiler angle="radian">: body `euler` and `axisangle` in radians, hinge `range` and
  `ref` in radians (no conversion). End-effector: body `ee`.
-->
<mujoco model="radian_compiler">
  <compiler angle="radian"/>
  <worldbody>
    <body name="base" pos="0.1 -0.2 0.05" euler="0 0 0.5">
      <body name="link1" pos="0 0 0.15">
        <joint name="shoulder" axis="0 0 1" range="-2.5 2.5"/>
        <geom type="capsule" size="0.03" fromto="0 0 0 0 0 0.2"/>
        <body name="link2" pos="0 0 0.2" euler="1.5707963267948966 0 0.3">
          <joint name="elbow" axis="0 0 1" range="-2 2" ref="0.4"/>
          <geom type="capsule" size="0.03" fromto="0 0 0 0.25 0 0"/>
          <body name="link3" pos="0.25 0 0" axisangle="0 0 1 -0.7">
            <joint name="wrist" axis="0 1 0" range="-1.2 1.9"/>
            <geom type="sphere" size="0.02"/>
            <body name="ee" pos="0.08 0 0" axisangle="1 0 0 3.141592653589793"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
