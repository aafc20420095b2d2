<!--
  Covers <default> classes: the top-level (main) default, nested classes (arm > wrist, arm > slider),
  `class` on a joint, `childclass` on a body (it applies to the body's OWN joint as well as its
  descendants), an explicit `class` overriding the inherited childclass, an attribute written on
  the joint overriding its class, and the joint `type` coming from a class (slider). Degrees.
  End-effector: body `flange`.
-->
<mujoco model="defaults_classes">
  <default>
    <joint axis="0 1 0" range="-90 90"/>
    <default class="arm">
      <joint axis="0 0 1" range="-170 170" damping="0.5"/>
      <default class="wrist">
        <joint axis="1 0 0" range="-120 120" ref="10"/>
      </default>
      <default class="slider">
        <joint type="slide" axis="0 0 1" range="-0.05 0.15"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="base">
      <body name="link1" pos="0 0 0.1">
        <!-- main default: axis 0 1 0, range ±90° -->
        <joint name="j1"/>
        <geom type="sphere" size="0.03"/>
        <body name="link2" pos="0 0 0.2" childclass="arm">
          <!-- childclass of its own body: axis 0 0 1 -->
          <joint name="j2"/>
          <geom type="sphere" size="0.03"/>
          <body name="link3" pos="0.2 0 0" euler="0 90 0">
            <!-- inherits childclass "arm", axis written explicitly overrides it -->
            <joint name="j3" axis="0 1 0"/>
            <geom type="sphere" size="0.03"/>
            <body name="link4" pos="0 0 0.15" childclass="wrist">
              <!-- wrist: axis 1 0 0, ref 10° -->
              <joint name="j4"/>
              <geom type="sphere" size="0.03"/>
              <body name="link5" pos="0.05 0 0">
                <!-- explicit class beats the inherited childclass "wrist": slide along z -->
                <joint name="j5" class="slider"/>
                <geom type="sphere" size="0.02"/>
                <body name="flange" pos="0 0 0.05"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
