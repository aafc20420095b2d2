<!--
  One hinge about z, the end-effector 0.5 m from its axis: the time lower bound's analytic case
  (src/scp/time_bound/tests.rs, tests/solve.rs). End-effector: body `tip`.
-->
<mujoco model="one_joint">
  <compiler angle="radian"/>
  <worldbody>
    <body name="arm" pos="0 0 0.1">
      <joint name="turn" axis="0 0 1" range="-3 3"/>
      <geom type="capsule" size="0.02" fromto="0 0 0 0.5 0 0"/>
      <body name="tip" pos="0.5 0 0"/>
    </body>
  </worldbody>
</mujoco>
