<!--
  Three-link planar arm with elastic joints and separate rotor DOFs, in a horizontal
  plane (taskff, SPEC §10): the papers' arm (flexible_arm.xml) with a third, shorter link.

  Equations of motion (SPEC §10, N = 3, no gravity in the plane of motion):
      M(q) q'' + C(q, q') + K (q - gamma) = 0
      J gamma'' + B gamma' + K (gamma - q) = tau
  Construction, by the convention of docs/plant.md (Bring your own arm):
  - links: uniform rods; links 1 and 2 of mass 1 and length 1 (COM at 0.5, inertia 1/12
    about z), link 3 of mass 0.5 and length 0.5 (COM at 0.25, inertia 0.5 * 0.5^2 / 12);
    hinges q1 (shoulder), q2, q3 (relative), axes along z, no gravity.
  - rotors: hinges gamma1 … gamma3 at the joints, on the link before each (relative to
    it, like q_i), of inertia J = 2, 2, 1 (the joint armature: J gamma'^2 / 2 alone), and
    a token mass (1e-9) that MuJoCo requires of moving bodies.
  - springs: fixed tendons q_i - gamma_i of stiffness K = 200, 200, 100, rest length 0.
  - drives: motors drive1 … drive3 on the rotor joints.
  - payload: a point mass at the tip of link 3, mass 0 by default.
-->
<mujoco model="arm3">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="0.00274725274725" integrator="RK4" gravity="0 0 0">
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
    <material name="link3" rgba="0.25 0.65 0.30 1"/>
    <material name="rotor" rgba="0.30 0.30 0.32 1"/>
    <material name="marker" rgba="0.95 0.95 0.20 1"/>
    <material name="payload" rgba="0.80 0.15 0.15 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.5 -1.5 4" dir="0 0.3 -1" diffuse="0.6 0.6 0.6" castshadow="true"/>
    <geom name="floor" type="plane" pos="0 0 -0.3" size="4 4 1" material="floor"/>
    <camera name="top" pos="0.5 0.5 6" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="oblique" pos="0.5 -2.5 4.2" xyaxes="1 0 0 0 0.788 0.616" fovy="50"/>

    <body name="rotor1" pos="0 0 -0.12">
      <joint name="gamma1" type="hinge" axis="0 0 1" armature="2" damping="0"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <geom name="rotor1" type="cylinder" size="0.16 0.05" material="rotor"/>
      <geom name="rotor1_marker" type="box" pos="0 0.09 0.055" size="0.018 0.075 0.012" material="marker"/>
    </body>

    <body name="link1" pos="0 0 0">
      <joint name="q1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.5 0 0" mass="1" diaginertia="1e-4 0.0833333333333333 0.0833333333333333"/>
      <geom name="link1" type="capsule" fromto="0 0 0 1 0 0" size="0.045" material="link1"/>
      <geom name="shoulder" type="cylinder" size="0.07 0.06" material="link1"/>

      <body name="rotor2" pos="1 0 -0.12">
        <joint name="gamma2" type="hinge" axis="0 0 1" armature="2" damping="0"/>
        <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
        <geom name="rotor2" type="cylinder" size="0.13 0.05" material="rotor"/>
        <geom name="rotor2_marker" type="box" pos="0 0.075 0.055" size="0.018 0.06 0.012" material="marker"/>
      </body>

      <body name="link2" pos="1 0 0">
        <joint name="q2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="1e-4 0.0833333333333333 0.0833333333333333"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1 0 0" size="0.04" material="link2"/>
        <geom name="elbow" type="cylinder" size="0.065 0.06" material="link2"/>

        <body name="rotor3" pos="1 0 -0.12">
          <joint name="gamma3" type="hinge" axis="0 0 1" armature="1" damping="0"/>
          <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
          <geom name="rotor3" type="cylinder" size="0.10 0.05" material="rotor"/>
          <geom name="rotor3_marker" type="box" pos="0 0.06 0.055" size="0.015 0.045 0.012" material="marker"/>
        </body>

        <body name="link3" pos="1 0 0">
          <joint name="q3" type="hinge" axis="0 0 1"/>
          <inertial pos="0.25 0 0" mass="0.5" diaginertia="5e-5 0.0104166666666667 0.0104166666666667"/>
          <geom name="link3" type="capsule" fromto="0 0 0 0.5 0 0" size="0.035" material="link3"/>
          <geom name="wrist" type="cylinder" size="0.055 0.06" material="link3"/>

          <body name="payload" pos="0.5 0 0">
            <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
            <geom name="payload" type="sphere" size="0.05" material="payload"/>
            <site name="tip" pos="0 0 0" size="0.01"/>
          </body>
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
    <fixed name="spring3" stiffness="100" damping="0" springlength="0">
      <joint joint="q3" coef="1"/>
      <joint joint="gamma3" coef="-1"/>
    </fixed>
  </tendon>

  <actuator>
    <motor name="drive1" joint="gamma1" gear="1"/>
    <motor name="drive2" joint="gamma2" gear="1"/>
    <motor name="drive3" joint="gamma3" gear="1"/>
  </actuator>
</mujoco>
