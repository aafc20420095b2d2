<!--
  Dynamics: the compiler's mass settings — inertiafromgeom="true" (the geoms override an
  <inertial>; a body whose geoms weigh nothing keeps its <inertial>), `boundmass` and
  `boundinertia` (raising a light body and giving the massless flange a mass), `balanceinertia`
  (an inertial that violates A + B >= C becomes its mean), `settotalmass` (every mass and
  inertia scaled, the world-fixed base's included), and `<flag damper="disable"/>` (joint damping
  off) with `<option gravity>`. Degrees. End-effector: body `flange`.
-->
<mujoco model="dynamics_compiler">
  <compiler inertiafromgeom="true" boundmass="0.05" boundinertia="1e-4" balanceinertia="true" settotalmass="12"/>
  <option gravity="0 0 -9.80665">
    <flag damper="disable"/>
  </option>
  <default>
    <joint damping="3" armature="0.05" axis="0 1 0" range="-150 150"/>
  </default>
  <worldbody>
    <body name="base">
      <geom type="cylinder" size="0.1 0.05" mass="5"/>
      <body name="l1" pos="0 0 0.1">
        <joint name="j1" axis="0 0 1"/>
        <inertial pos="0 0 0.1" mass="9" diaginertia="1 1 1"/>
        <geom type="capsule" size="0.04" fromto="0 0 0 0 0 0.3"/>
        <body name="l2" pos="0 0 0.3">
          <joint name="j2"/>
          <!-- massless geom: the <inertial> stays, and it is unbalanced (0.01 + 0.02 < 0.05) -->
          <inertial pos="0.1 0 0" mass="1.5" diaginertia="0.01 0.02 0.05"/>
          <geom type="box" size="0.1 0.02 0.02" pos="0.1 0 0" mass="0"/>
          <body name="l3" pos="0.25 0 0">
            <joint name="j3"/>
            <!-- lighter than boundmass, moments below boundinertia -->
            <geom type="sphere" size="0.01" pos="0.1 0 0" density="100"/>
            <body name="flange" pos="0.15 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
