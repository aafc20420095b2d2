<!--
  Franka Research 3 v2 (FR3 v2) arm: trajopt's own MJCF description (kinematics, limits, inertials;
  no meshes).

  Sources (Franka's published parameters):
    * kinematics, inertials, joint dynamics: franka_description 1.0.1 (frankarobotics/franka_description,
      Apache-2.0), robots/fr3v2/{kinematics,inertials,dynamics}.yaml. Body frames follow Franka's
      convention: every joint turns about its body's local z axis; joint i's origin relative to body
      i-1 is (x y z, roll) from kinematics.yaml, i.e. the modified DH table
      d1 = 0.333, d3 = 0.316, a4 = 0.0825, a5 = -0.0825, d5 = 0.384, a7 = 0.088, flange d = 0.107.
    * joint ranges: the FR3 v2 joint-space limits as used by MuJoCo Menagerie's franka_fr3_v2 model
      (+-2.9007, +-1.8361, +-2.9007, [-3.0770, -0.1169], +-2.8763, [0.4398, 4.6216], +-3.0508 rad).
      NOTE: franka_description 1.0.1 robots/fr3v2/joint_limits.yaml lists narrower limits
      (+-2.7437, +-1.7837, +-2.9007, [-3.0421, -0.1518], +-2.8065, [0.5445, 4.5169], +-3.0159), the
      ones used by the original OpenSCvx example as angle_min/angle_max.
    * effort limits: joint_limits.yaml (87 N·m for joints 1-4, 12 N·m for 5-7) as actuatorfrcrange.
    * joint armature (the motor and gearbox's reflected rotor inertia, added to the mass matrix's
      diagonal): 0.195 kg·m² for every joint, the value MuJoCo Menagerie's franka_fr3_v2 model
      (google-deepmind/mujoco_menagerie, franka_fr3_v2/fr3v2.xml, class "fr3v2") publishes.
      frictionloss is kept for MuJoCo; trajopt's dynamics do not model joint friction.
      Velocity limits (2.62 2.62 2.62 2.62 5.26 4.18 5.26 rad/s, joint_limits.yaml) have no place in
      MJCF and are not written here.
    * collision capsules: radii/lengths of franka_description's self-collision capsules
      (robots/common/franka_arm.xacro, safety distance 0), as capsule `fromto` in the link frames.

  Units: <compiler angle="radian"> deliberately: every range and the keyframe are in radians as
  published. Orientations are written as axisangle with the full-precision pi/2 so that the
  compiled body rotations are exact to rounding (|error| < 1e-15).

  Bodies: world > base > fr3v2_link0 > fr3v2_link1 ... fr3v2_link7 > fr3v2_link8 (flange, leaf,
  the end-effector). At q = 0 the flange pose is
    T_home = [[1,0,0,0.088],[0,-1,0,0],[0,0,-1,0.926],[0,0,0,1]]   (0.926 = 0.333+0.316+0.384-0.107).
-->
<mujoco model="fr3v2">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="fr3v2">
      <joint type="hinge" axis="0 0 1" damping="0.003" armature="0.195" frictionloss="0.2"/>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.8 0.8 0.8 0.4"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="fr3v2">
      <body name="fr3v2_link0">
        <inertial pos="-0.0172 0.0004 0.0745" mass="3.85"
          fullinertia="0.009 0.0115 0.0085 0 0.002 0"/>
        <geom name="fr3v2_link0_capsule" class="collision" size="0.06" fromto="-0.09 0 0.06 -0.06 0 0.06"/>

        <body name="fr3v2_link1" pos="0 0 0.333">
          <inertial pos="-0.00458 0.027016 -0.0618" mass="2.4377"
            fullinertia="0.02324 0.02146 0.0055 0.000333 -0.000676 0.003739"/>
          <joint name="fr3v2_joint1" range="-2.9007 2.9007" actuatorfrcrange="-87 87"/>
          <geom name="fr3v2_link1_capsule" class="collision" size="0.06" fromto="0 0 -0.333 0 0 -0.05"/>

          <body name="fr3v2_link2" axisangle="1 0 0 -1.5707963267948966">
            <inertial pos="-0.003473 -0.168509 -0.010479" mass="2.2375"
              fullinertia="0.019026 0.00566 0.017114 0.001241 0.000499 -0.001804"/>
            <joint name="fr3v2_joint2" range="-1.8361 1.8361" actuatorfrcrange="-87 87"/>
            <geom name="fr3v2_link2_capsule" class="collision" size="0.06" fromto="0 0 -0.06 0 0 0.06"/>

            <body name="fr3v2_link3" pos="0 -0.316 0" axisangle="1 0 0 1.5707963267948966">
              <inertial pos="0.092968 0.01801 0.033533" mass="2.185794"
                fullinertia="0.010225 0.012398 0.006877 0.001144 0.003497 0.002156"/>
              <joint name="fr3v2_joint3" range="-2.9007 2.9007" actuatorfrcrange="-87 87"/>
              <geom name="fr3v2_link3_capsule" class="collision" size="0.06" fromto="0 0 -0.22 0 0 -0.07"/>

              <body name="fr3v2_link4" pos="0.0825 0 0" axisangle="1 0 0 1.5707963267948966">
                <inertial pos="-0.068745 0.092947 0.011195" mass="2.175867"
                  fullinertia="0.008878 0.007628 0.010295 -0.003749 0.001139 -0.00046"/>
                <joint name="fr3v2_joint4" range="-3.0770 -0.1169" actuatorfrcrange="-87 87"/>
                <geom name="fr3v2_link4_capsule" class="collision" size="0.06" fromto="0 0 -0.06 0 0 0.06"/>

                <body name="fr3v2_link5" pos="-0.0825 0.384 0" axisangle="1 0 0 -1.5707963267948966">
                  <inertial pos="-0.004197 0.010257 -0.058103" mass="2.174817"
                    fullinertia="0.031874 0.029674 0.004751 0.000134 -0.000265 -0.004734"/>
                  <joint name="fr3v2_joint5" range="-2.8763 2.8763" actuatorfrcrange="-12 12"/>
                  <geom name="fr3v2_link5_capsule" class="collision" size="0.06" fromto="0 0 -0.31 0 0 -0.21"/>
                  <geom name="fr3v2_link5_capsule_back" class="collision" size="0.025" fromto="0 0.08 -0.2 0 0.08 -0.06"/>

                  <body name="fr3v2_link6" axisangle="1 0 0 1.5707963267948966">
                    <inertial pos="0.070958 -0.014137 -0.035324" mass="1.567617"
                      fullinertia="0.00286 0.00391 0.00453 -0.000553 -0.000638 -0.00024"/>
                    <joint name="fr3v2_joint6" range="0.4398 4.6216" actuatorfrcrange="-12 12"/>
                    <geom name="fr3v2_link6_capsule" class="collision" size="0.05" fromto="0 0 -0.07 0 0 0.01"/>

                    <body name="fr3v2_link7" pos="0.088 0 0" axisangle="1 0 0 1.5707963267948966">
                      <inertial pos="0.008204 0.001156 0.061016" mass="0.682876"
                        fullinertia="0.000899 0.001099 0.000702 0 -0.000013 -0.000022"/>
                      <joint name="fr3v2_joint7" range="-3.0508 3.0508" actuatorfrcrange="-12 12"/>
                      <geom name="fr3v2_link7_capsule" class="collision" size="0.04" fromto="0 0 -0.06 0 0 0.08"/>
                      <!-- Franka's capsule at (0.06 0 0.082) along x, in a frame turned by Rz(pi/4). -->
                      <geom name="fr3v2_link7_capsule_side" class="collision" size="0.03"
                        fromto="0.0388909 0.0388909 0.082 0.0459619 0.0459619 0.082"/>

                      <!-- Flange: the end-effector frame (Franka's joint8 / link8). -->
                      <body name="fr3v2_link8" pos="0 0 0.107"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 0 0 -1.5707963267948966 0 1.5707963267948966 -0.7853981633974483"/>
  </keyframe>
</mujoco>
