<!--
  Collision-capsule test model: every geom shape on a 3-joint arm, meshes from ../meshes
  (cube.stl ASCII, wedge_binary.stl binary STL, link.obj OBJ), a welded off-chain body ('hand',
  no joint) whose geoms fold into link3, a visual-only geom (contype=conaffinity=0) that must be
  ignored, and a plane that is skipped. End-effector: the site 'tcp' on link3.
  MuJoCo reads binary STL only, so it refuses cube.stl (ASCII): this model is for trajopt's
  reader, not for MuJoCo.
-->
<mujoco model="mesh_arm">
  <compiler angle="radian" meshdir="../meshes"/>
  <asset>
    <mesh name="cube" file="cube.stl"/>
    <mesh name="wedge" file="wedge_binary.stl" scale="1 2 1"/>
    <mesh file="link.obj"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="base">
      <geom name="base_cube" type="mesh" mesh="cube" pos="0 0 0.05"/>
      <body name="link1" pos="0 0 0.1">
        <joint name="j1" axis="0 0 1"/>
        <geom name="link1_cyl" type="cylinder" size="0.04 0.05" pos="0 0 0.05"/>
        <geom name="link1_visual" type="sphere" size="0.2" contype="0" conaffinity="0"/>
        <body name="link2" pos="0 0 0.1">
          <joint name="j2" axis="0 1 0"/>
          <geom name="link2_obj" type="mesh" mesh="link"/>
          <geom name="link2_ellipsoid" type="ellipsoid" size="0.03 0.03 0.08" pos="0 0 0.2"/>
          <body name="link3" pos="0 0 0.4">
            <joint name="j3" axis="0 1 0"/>
            <geom name="link3_capsule" type="capsule" fromto="0 0 0 0 0 0.2" size="0.03"/>
            <geom name="link3_wedge" type="mesh" mesh="wedge" pos="0 0 0.0"/>
            <site name="tcp" pos="0 0 0.25"/>
            <body name="hand" pos="0 0 0.25" euler="0 1.5707963267948966 0">
              <geom name="hand_box" type="box" size="0.02 0.05 0.01"/>
              <geom name="hand_sphere" type="sphere" size="0.015" pos="0.03 0 0"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <keyframe>
    <key name="folded" qpos="0 1.5 2.5"/>
    <key name="crash" qpos="0 1.6 2.6"/>
  </keyframe>
</mujoco>
