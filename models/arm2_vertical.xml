<!--
  The papers' two-link arm (flexible_arm.xml) in a vertical plane, under gravity (taskff,
  SPEC §10): the same links, rotors, springs and drives, the hinge axes along -y so that
  the arm moves in the x-z plane and gravity (0 0 -9.81) loads it.

  Equations of motion (SPEC §10, N = 2):
      M(q) q'' + C(q, q') + g(q) + K (q - gamma) = 0
      J gamma'' + B gamma' + K (gamma - q) = tau
  q1 is the shoulder's angle above the horizontal (+x), q2 the elbow's relative angle; the
  servo compensates g from this (the nominal) model and holds the rotors where the
  springs carry the links (docs/plant.md). Construction as flexible_arm.xml, turned: a
  point (x, y, z) there is (x, -z, y) here, the cylinders' axes along -y.
-->
<mujoco model="arm2_vertical">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="0.00274725274725" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>

  <visual>
    <global offwidth="1920" offheight="1080"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.70 0.72 0.75"
             width="512" height="512" mark="edge" markrgb="0.45 0.47 0.5"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.05"/>
    <material name="link1" rgba="0.20 0.45 0.80 1"/>
    <material name="link2" rgba="0.90 0.50 0.15 1"/>
    <material name="rotor" rgba="0.30 0.30 0.32 1"/>
    <material name="marker" rgba="0.95 0.95 0.20 1"/>
    <material name="payload" rgba="0.80 0.15 0.15 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.5 -3 3" dir="0 0.7 -0.7" diffuse="0.6 0.6 0.6" castshadow="true"/>
    <geom name="floor" type="plane" pos="0 0 -2.3" size="4 4 1" material="floor"/>
    <!-- A wall behind the plane of motion, so that the side cameras see more than the sky. -->
    <geom name="wall" type="plane" pos="0.5 1 0" zaxis="0 -1 0" size="4 4 1" material="floor"/>
    <!-- From the side: "oblique" a little from above, "top" level with the shoulder. -->
    <camera name="oblique" pos="0.5 -5 1.6" xyaxes="1 0 0 0 0.3 0.954" fovy="50"/>
    <camera name="top" pos="0.5 -5 0.3" xyaxes="1 0 0 0 0 1" fovy="50"/>

    <body name="rotor1" pos="0 0.12 0">
      <joint name="gamma1" type="hinge" axis="0 -1 0" armature="2" damping="0"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <geom name="rotor1" type="cylinder" size="0.16 0.05" zaxis="0 -1 0" material="rotor"/>
      <geom name="rotor1_marker" type="box" pos="0 -0.055 0.09" size="0.018 0.012 0.075" material="marker"/>
    </body>

    <body name="link1" pos="0 0 0">
      <joint name="q1" type="hinge" axis="0 -1 0"/>
      <inertial pos="0.5 0 0" mass="1" diaginertia="1e-4 0.0833333333333333 0.0833333333333333"/>
      <geom name="link1" type="capsule" fromto="0 0 0 1 0 0" size="0.045" material="link1"/>
      <geom name="shoulder" type="cylinder" size="0.07 0.06" zaxis="0 -1 0" material="link1"/>

      <body name="rotor2" pos="1 0.12 0">
        <joint name="gamma2" type="hinge" axis="0 -1 0" armature="2" damping="0"/>
        <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
        <geom name="rotor2" type="cylinder" size="0.13 0.05" zaxis="0 -1 0" material="rotor"/>
        <geom name="rotor2_marker" type="box" pos="0 -0.055 0.075" size="0.018 0.012 0.06" material="marker"/>
      </body>

      <body name="link2" pos="1 0 0">
        <joint name="q2" type="hinge" axis="0 -1 0"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="1e-4 0.0833333333333333 0.0833333333333333"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1 0 0" size="0.04" material="link2"/>
        <geom name="elbow" type="cylinder" size="0.065 0.06" zaxis="0 -1 0" material="link2"/>

        <body name="payload" pos="1 0 0">
          <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
          <geom name="payload" type="sphere" size="0.06" material="payload"/>
          <site name="tip" pos="0 0 0" size="0.01"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="spring1" stiffness="200" damping="0" springlength="0">
      <joint joint="q1" coef="1"/>
      <joint joint="gamma1" coef="-1"/>
    </fixed>
    <fixed name="spring2" stiffness="200" damping="0" springlength="0">
      <joint joint="q2" coef="1"/>
      <joint joint="gamma2" coef="-1"/>
    </fixed>
  </tendon>

  <actuator>
    <motor name="drive1" joint="gamma1" gear="1"/>
    <motor name="drive2" joint="gamma2" gear="1"/>
  </actuator>
</mujoco>
