<!--
  Dynamics: masses from geoms (MuJoCo's inertiafromgeom="auto", the default): no body of the arm
  has an <inertial>. Covers every primitive (sphere, capsule, cylinder, box, ellipsoid), `size`
  and `fromto` forms (along a `fromto`, a box or ellipsoid is size[0] wide both ways, as MuJoCo
  reads it), `mass` over `density`, densities from a class and a childclass, a geom in a
  <frame>, several turned geoms per body (principal axes off the body axes), a shell
  (`shellinertia`), a geom with density 0, a visual geom outside `inertiagrouprange`, joint
  damping and armature from defaults and childclass, a tilted `<option gravity>`, and an
  off-chain branch with a hinge (welded at its `ref`) lumped into its chain parent.
  Degrees. End-effector: body `tool`.
-->
<mujoco model="dynamics_geoms">
  <compiler inertiagrouprange="0 2"/>
  <option gravity="0.5 -0.3 -9.7"/>
  <default>
    <joint damping="0.2" armature="0.01"/>
    <geom density="800"/>
    <default class="alu">
      <geom density="2700"/>
      <joint damping="0.05" armature="0.02"/>
    </default>
    <default class="visual">
      <geom group="3" density="5000"/>
    </default>
  </default>
  <worldbody>
    <body name="base" pos="0 0 0.1">
      <geom type="cylinder" size="0.08 0.05"/>
      <body name="shoulder" pos="0 0 0.1">
        <joint name="j1" axis="0 0 1" range="-170 170"/>
        <geom type="cylinder" size="0.05 0.06"/>
        <geom type="box" size="0.03 0.04 0.02" pos="0.04 0 0.05" euler="0 20 35"/>
        <body name="upper" pos="0 0.06 0.08" euler="-90 0 0" childclass="alu">
          <joint name="j2" axis="0 0 1" range="-120 120"/>
          <geom type="capsule" size="0.035" fromto="0 0 0 0.3 0.02 0"/>
          <geom type="ellipsoid" size="0.04 0.03 0.05" pos="0.15 0 0.03" euler="10 0 -25"/>
          <geom type="sphere" size="0.2" class="visual"/>
          <body name="fore" pos="0.3 0 0">
            <joint name="j3" axis="0 0 1" range="-150 150" damping="0.7"/>
            <frame pos="0.12 0 0" euler="0 0 15">
              <geom type="cylinder" size="0.025" fromto="0 0 0 0.12 0 0.01" mass="0.6"/>
            </frame>
            <geom type="box" size="0.02" fromto="0 0 -0.02 0 0 0.03" mass="0.25"/>
            <geom type="sphere" size="0.03" density="0"/>
            <body name="wrist" pos="0.26 0 0" euler="0 90 0">
              <joint name="j4" type="slide" axis="0 0 1" range="-0.05 0.05" armature="0"/>
              <geom type="sphere" size="0.03" shellinertia="true" density="30"/>
              <geom type="ellipsoid" size="0.02" fromto="0 -0.03 0.02 0 0.03 0.02" mass="0.1"/>
              <body name="hand" pos="0 0 0.05">
                <joint name="j5" axis="1 0 0" range="-90 90"/>
                <geom type="box" size="0.04 0.02 0.015"/>
                <body name="finger" pos="0.03 0.02 0.02" euler="0 0 20">
                  <joint name="finger_joint" axis="0 1 0" range="-30 30" ref="12"/>
                  <geom type="capsule" size="0.008 0.02" pos="0.02 0 0" euler="0 90 0"/>
                </body>
                <body name="tool" pos="0 0 0.04"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
