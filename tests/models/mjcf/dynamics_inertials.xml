<!--
  Dynamics: explicit <inertial>s in every form — `diaginertia` with each orientation (`quat`,
  `axisangle`, `euler`, `xyaxes`, `zaxis`), `fullinertia` — one inside a <frame>, mesh-free geoms
  that must NOT count (inertiafromgeom="auto" keeps the <inertial>), joint anchors and `ref`s,
  per-joint and class damping/armature, and two off-chain slide fingers (welded at 0 and at their
  `ref`) lumped into the hand. Radians, eulerseq="zyx". End-effector: site `tcp`.
-->
<mujoco model="dynamics_inertials">
  <compiler angle="radian" eulerseq="zyx"/>
  <default>
    <default class="arm">
      <joint damping="1.5" armature="0.3"/>
    </default>
    <default class="finger">
      <joint type="slide" axis="0 1 0" range="0 0.04" damping="0.1" armature="0.05"/>
    </default>
  </default>
  <worldbody>
    <body name="link0">
      <inertial pos="0 0 0.05" mass="4" diaginertia="0.02 0.02 0.01"/>
      <body name="link1" pos="0 0 0.2" childclass="arm">
        <joint name="j1" axis="0 0 1" range="-2.8 2.8"/>
        <inertial pos="0.01 -0.02 -0.05" quat="0.9 0.1 -0.3 0.2" mass="3.1" diaginertia="0.03 0.025 0.012"/>
        <geom type="sphere" size="0.5"/>
        <body name="link2" quat="0.7071067811865476 -0.7071067811865476 0 0">
          <joint name="j2" axis="0 0 1" pos="0 0.01 0" ref="0.3" range="-1.7 1.7"/>
          <inertial pos="0.003 -0.12 0.01" axisangle="0.3 0.4 -1 0.7" mass="2.4" diaginertia="0.02 0.006 0.018"/>
          <body name="link3" pos="0 -0.3 0" quat="0.7071067811865476 0.7071067811865476 0 0">
            <joint name="j3" axis="0 0 1" range="-2.8 2.8" damping="0.4"/>
            <inertial pos="0.05 0.02 -0.03" euler="0.4 -0.2 1.1" mass="2.0" diaginertia="0.012 0.01 0.007"/>
            <body name="link4" pos="0.08 0 0" quat="0.7071067811865476 0.7071067811865476 0 0">
              <joint name="j4" axis="0 0 1" range="-3 -0.1" armature="0.1"/>
              <frame pos="0 0.05 0" euler="0.3 0 0">
                <inertial pos="-0.05 0.04 0.01" xyaxes="1 0.2 0 -0.1 1 0.3" mass="2.2" diaginertia="0.009 0.008 0.01"/>
              </frame>
              <body name="link5" pos="-0.08 0.38 0" quat="0.7071067811865476 -0.7071067811865476 0 0">
                <joint name="j5" axis="0 0 1" range="-2.8 2.8"/>
                <inertial pos="0 0.01 -0.06" zaxis="0.2 -0.1 1" mass="1.7" diaginertia="0.03 0.028 0.004"/>
                <body name="hand" quat="0.7071067811865476 0.7071067811865476 0 0">
                  <joint name="j6" axis="0 0 1" range="-0.5 3.7"/>
                  <inertial pos="0.06 -0.01 -0.03" mass="1.3" fullinertia="0.0029 0.0039 0.0045 -0.00055 -0.00064 -0.00024"/>
                  <site name="tcp" pos="0.088 0 -0.1" euler="3.14159 0 0"/>
                  <body name="left_finger" pos="0.088 0.02 -0.12">
                    <joint name="left" class="finger"/>
                    <inertial pos="0 0.01 -0.02" mass="0.02" diaginertia="2e-6 2e-6 1e-6"/>
                  </body>
                  <body name="right_finger" pos="0.088 -0.02 -0.12" euler="3.14159 0 0">
                    <joint name="right" class="finger" ref="0.01"/>
                    <inertial pos="0 0.01 -0.02" mass="0.02" diaginertia="2e-6 2e-6 1e-6"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
