<!--
  Universal Robots UR5e arm: trajopt's own MJCF description (kinematics, limits, inertials,
  collision capsules; no meshes).

  Sources (Universal Robots' published parameters, "DH parameters for calculations of kinematics and
  dynamics", UR5e column):
    * kinematics: the standard DH table
          joint   a [m]     d [m]    alpha [rad]
            1     0         0.1625    pi/2
            2    -0.425     0         0
            3    -0.3922    0         0
            4     0         0.1333    pi/2
            5     0         0.0997   -pi/2
            6     0         0.0996    0
      Body frames: body i (the link moved by joint i) has the frame of DH frame i-1 turned by
      theta_i, so every joint turns about its body's local z axis, and body i+1 sits at
      pos = (a_i, 0, d_i), orientation Rx(alpha_i) in body i. The flange body ('flange', the
      tool0 frame, DH frame 6) is the unique leaf. The base body is the UR base frame (the
      controller's "base"; ROS's base_link is this turned by pi about z).
    * joint ranges: +-2 pi rad for every joint (the published +-360 deg; the elbow is limited to
      +-pi in practice by self-collision, not by the joint).
    * effort limits (published maximum joint torques): 150 N·m for joints 1-3 (size-3 joints),
      28 N·m for joints 4-6 (size-1 joints), as actuatorfrcrange.
    * masses (published link masses): 3.761, 8.058, 2.846, 1.37, 1.3, 0.365 kg; centres of mass:
      the published ones, given in DH frame i, written here in body i as (a_i, 0, d_i) + Rx(alpha_i)
      c_i. The published table gives no inertia tensors: these are those of solid cylinders of the
      link's mass around its main axis (radius / length: shoulder 0.06/0.15 along z, upper arm
      0.06/0.425 along x, forearm 0.05/0.392 along x, wrists 0.045/0.12, 0.045/0.12, 0.045/0.05
      along z), the same approximation as UR's own URDF. Plausible, not measured.
    * collision capsules: sized to the real arm (base ø 128 mm, shoulder / elbow / wrist housings
      ø ~120 / ~110 / ~90 mm, upper arm and forearm tubes ø ~110 / ~90 mm), placed where the real
      links are: the DH table collapses the arm into one plane, but the real upper arm lies
      0.138 m along the joint-2 axis from the shoulder axis, the forearm 0.007 m (0.138 - 0.131), and
      the wrist-1 housing between there and the wrist-2 axis (d4 = 0.1333). Radii: 0.06 shoulder
      and upper arm housings, 0.055 upper-arm tube and elbow, 0.045-0.05 forearm, 0.045 wrists.

  Units: <compiler angle="radian">; orientations as axisangle with the full-precision pi/2.
  At q = 0 the flange pose is
    T_home = [[1,0,0,-0.8172],[0,0,-1,-0.2329],[0,1,0,0.0628],[0,0,0,1]]
  (x = a2 + a3, y = -(d4 + d6), z = d1 - d5), as in UR's DH forward kinematics.
  Cross-checked with MuJoCo 4.0.1 against MuJoCo Menagerie's universal_robots_ur5e at q = 0, the
  home keyframe and 20 random configurations: flange(q) = Rz(pi/2) · wrist_3_link(q) · F with the
  flange offset F = (0.0996 m along wrist_3_link's y, turned by Rx(-pi/2)), Rz(pi/2) because
  Menagerie's world is this model's turned by -pi/2 about z (its base body is ROS's base_link).
  Rotations agree to 1e-15; positions to 1.1 mm, the rounding of Menagerie's lengths (0.163,
  0.392, 0.127 + 0.138 - 0.131 = 0.134, 0.1 against 0.1625, 0.3922, 0.1333, 0.0997).
-->
<mujoco model="ur5e">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="ur5e">
      <joint type="hinge" axis="0 0 1" range="-6.283185307179586 6.283185307179586"/>
      <default class="size3">
        <joint actuatorfrcrange="-150 150" damping="0.1" armature="0.1"/>
      </default>
      <default class="size1">
        <joint actuatorfrcrange="-28 28" damping="0.1" armature="0.1"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.6 0.7 0.9 0.4"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="ur5e">
      <geom name="base_capsule" class="collision" size="0.064" fromto="0 0 0.02 0 0 0.03"/>

      <body name="shoulder_link">
        <inertial pos="0 -0.00193 0.13689" mass="3.761" diaginertia="0.0104368 0.0104368 0.0067698"/>
        <joint name="shoulder_pan_joint" class="size3"/>
        <geom name="shoulder_capsule" class="collision" size="0.06" fromto="0 0 0.09 0 0 0.16"/>

        <body name="upper_arm_link" pos="0 0 0.1625" axisangle="1 0 0 1.5707963267948966">
          <inertial pos="-0.2125 0 0.11336" mass="8.058" diaginertia="0.0145044 0.128542 0.128542"/>
          <joint name="shoulder_lift_joint" class="size3"/>
          <!-- shoulder-lift housing around the joint-2 axis, then the tube at 0.138 along it -->
          <geom name="upper_arm_housing" class="collision" size="0.06" fromto="0 0 0.05 0 0 0.15"/>
          <geom name="upper_arm_tube" class="collision" size="0.055" fromto="-0.07 0 0.138 -0.36 0 0.138"/>

          <body name="forearm_link" pos="-0.425 0 0">
            <inertial pos="-0.2422 0 0.0265" mass="2.846" diaginertia="0.0035575 0.0382227 0.0382227"/>
            <joint name="elbow_joint" class="size3"/>
            <geom name="elbow_housing" class="collision" size="0.055" fromto="0 0 0.06 0 0 0.12"/>
            <geom name="forearm_tube" class="collision" size="0.045" fromto="-0.06 0 0.007 -0.34 0 0.007"/>

            <body name="wrist_1_link" pos="-0.3922 0 0">
              <inertial pos="0 -0.01634 0.1315" mass="1.37" diaginertia="0.00233756 0.00233756 0.00138713"/>
              <joint name="wrist_1_joint" class="size1"/>
              <geom name="wrist_1_capsule" class="collision" size="0.045" fromto="0 0 0.03 0 0 0.09"/>

              <body name="wrist_2_link" pos="0 0 0.1333" axisangle="1 0 0 1.5707963267948966">
                <inertial pos="0 0.01634 0.0979" mass="1.3" diaginertia="0.00221813 0.00221813 0.00131625"/>
                <joint name="wrist_2_joint" class="size1"/>
                <geom name="wrist_2_capsule" class="collision" size="0.045" fromto="0 0 0 0 0 0.06"/>

                <body name="wrist_3_link" pos="0 0 0.0997" axisangle="1 0 0 -1.5707963267948966">
                  <inertial pos="0 0 0.098441" mass="0.365" diaginertia="0.000260823 0.000260823 0.000369562"/>
                  <joint name="wrist_3_joint" class="size1"/>
                  <geom name="wrist_3_capsule" class="collision" size="0.045" fromto="0 0 0 0 0 0.055"/>

                  <!-- Flange: the tool0 frame (DH frame 6), the end-effector. -->
                  <body name="flange" pos="0 0 0.0996"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 -1.5707963267948966 1.5707963267948966 -1.5707963267948966 -1.5707963267948966 0"/>
  </keyframe>
</mujoco>
