<!-- A collision mesh whose file is absent: capsules cannot be fitted (trajopt check notes it). -->
<mujoco model="missing_mesh">
  <compiler angle="radian"/>
  <asset>
    <mesh name="gone" file="absent_link.stl"/>
  </asset>
  <worldbody>
    <body name="link1">
      <joint name="j1" axis="0 0 1"/>
      <geom name="link1_mesh" type="mesh" mesh="gone"/>
      <body name="link2" pos="0 0 0.3">
        <joint name="j2" axis="0 1 0"/>
        <geom name="link2_capsule" type="capsule" fromto="0 0 0 0 0 0.3" size="0.04"/>
        <body name="link3" pos="0 0 0.3">
          <joint name="j3" axis="0 1 0"/>
          <geom name="link3_capsule" type="capsule" fromto="0 0 0 0 0 0.3" size="0.04"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
