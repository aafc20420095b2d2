<!--
  Dynamics: masses from mesh geoms, computed as MuJoCo does — a binary STL with a scale
  (`wedge_binary.stl`), an OBJ of quads (`link.obj`), and a non-convex L-shaped prism
  (`l_prism.stl`: the L (0,0) (0.2,0) (0.2,0.05) (0.05,0.05) (0.05,0.15) (0,0.15) m extruded over
  0.04 m, 20 outward triangles) with MuJoCo's default inertia="legacy" (which overcounts it:
  0.679 kg at 1000 kg/m³ instead of 0.6), with inertia="exact" and a scale turning it over, and
  read in a `refpos`/`refquat` frame; `mass` and `density` on mesh geoms, turned geoms, and a
  world-fixed mesh that does not count. Radians. End-effector: body `tip`.
-->
<mujoco model="dynamics_meshes">
  <compiler angle="radian" meshdir="../meshes"/>
  <asset>
    <mesh name="wedge" file="wedge_binary.stl" scale="1 2 1"/>
    <mesh file="link.obj"/>
    <mesh name="l_legacy" file="l_prism.stl"/>
    <mesh name="l_exact" file="l_prism.stl" inertia="exact" scale="1 1 -1.5"/>
    <mesh name="l_moved" file="l_prism.stl" refpos="0.1 0.05 0.02" refquat="0.9 0 0.3 0.1"/>
  </asset>
  <worldbody>
    <body name="base">
      <geom type="mesh" mesh="wedge"/>
      <body name="link1" pos="0 0 0.1">
        <joint name="j1" axis="0 0 1" range="-3 3"/>
        <geom type="mesh" mesh="link" density="2700"/>
        <body name="link2" pos="0 0 0.4" euler="0.3 0 0">
          <joint name="j2" axis="0 1 0" range="-2 2"/>
          <geom type="mesh" mesh="l_legacy" pos="0.02 0 0.05" euler="0 0.4 0.2"/>
          <geom type="mesh" mesh="wedge" mass="0.3" pos="0 0 0.1"/>
          <body name="link3" pos="0.2 0 0">
            <joint name="j3" axis="0 1 0" range="-2 2"/>
            <geom type="mesh" mesh="l_exact" mass="0.4"/>
            <geom type="mesh" mesh="l_moved" pos="0.05 0 0" density="500"/>
            <body name="tip" pos="0.1 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
