<!--
  Covers the non-euler orientation forms: `quat` NOT normalised (the compiler normalises it),
  `xyaxes` with a y axis that is not orthogonal to x (the compiler orthogonalises y against x and
  takes z = x × y), `zaxis` (minimal rotation taking z to the given vector) including the
  antiparallel case zaxis="0 0 -1" (MuJoCo: 180° about x), and a non-unit joint axis.
  Degrees (no compiler tag; none of these forms depend on the unit). End-effector: body `ee`.
-->
<mujoco model="orientations">
  <worldbody>
    <body name="l1" pos="0 0 0.1" quat="2 1 0 1">
      <joint name="q1" axis="0 0 2" range="-160 160"/>
      <geom type="sphere" size="0.03"/>
      <body name="l2" pos="0.1 0 0.2" xyaxes="1 0 0 1 1 0.5">
        <joint name="q2" axis="0 3 0" range="-100 100"/>
        <geom type="sphere" size="0.03"/>
        <body name="l3" pos="0 0.15 0" zaxis="0 0 -1">
          <joint name="q3" axis="1 0 1" range="-120 120"/>
          <geom type="sphere" size="0.03"/>
          <body name="l4" pos="0.05 0.05 0.1" zaxis="1 1 0">
            <joint name="q4" axis="0 0 1" range="-180 180"/>
            <geom type="sphere" size="0.03"/>
            <body name="ee" pos="0 0 0.06" xyaxes="0 1 0 -2 0 0.3"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
