<!--
  Covers <frame>: a frame with pos+orientation wrapping a body at worldbody level, a frame inside a
  body wrapping its child body, and a nested frame (frame in frame); a frame composes with the
  pose of the bodies it contains (body pose = frame pose * body pose as written). Degrees.
  End-effector: body `ee`.
-->
<mujoco model="frames">
  <worldbody>
    <frame pos="0.1 0 0.05" euler="0 0 90">
      <body name="l1" pos="0 0 0.1">
        <joint name="f1" axis="0 0 1" range="-170 170"/>
        <geom type="sphere" size="0.03"/>
        <frame pos="0 0 0.2" axisangle="1 0 0 -90">
          <frame pos="0.05 0 0" euler="0 30 0">
            <body name="l2" pos="0.1 0 0" euler="0 0 15">
              <joint name="f2" axis="0 0 1" range="-120 120"/>
              <geom type="sphere" size="0.03"/>
              <body name="l3" pos="0.2 0 0">
                <joint name="f3" axis="0 1 0" range="-90 90"/>
                <geom type="sphere" size="0.03"/>
                <frame quat="1 0 1 0">
                  <body name="ee" pos="0.05 0 0"/>
                </frame>
              </body>
            </body>
          </frame>
        </frame>
      </body>
    </frame>
  </worldbody>
</mujoco>
