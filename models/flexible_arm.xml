<!--
  Two-link planar arm with elastic joints and separate rotor DOFs (taskff, SPEC §1).

  Equations of motion (Gorinevsky, survey eqs. 8, 9):
      M(q) q'' + C(q, q') + K (q - gamma) = 0
      J gamma'' + B gamma' + K (gamma - q) = tau
  Construction:
  - links: uniform rods, mass 1, length 1 (COM at 0.5, inertia 1/12 about z);
    hinges q1 (shoulder) and q2 (elbow, relative), axes along z, no gravity.
  - rotors: hinges gamma1 (on the world, at the shoulder) and gamma2 (on link 1, at
    the elbow; relative to link 1, like q2). Their inertia J = 2 is the joint
    armature, which enters M only on its own diagonal, so the rotor kinetic energy is
    J gamma'^2 / 2 alone (Spong's assumption). The rotor bodies carry a token mass
    (1e-9) that MuJoCo requires of moving bodies; its effect is below 1e-8.
  - springs: fixed tendons q_i - gamma_i with stiffness K = 200, rest length 0.
  - drives: motors on the rotor joints; the PD servo and feedforward are computed by
    the plant at every integrator stage (src/arm_plant.cc).
  - payload: a point mass at the tip of link 2, mass 0 by default; the plant sets it.
  Joint names, tendon names and body names are the plant's interface: keep them.
-->
<mujoco model="flexible_arm">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="0.00274725274725" integrator="RK4" gravity="0 0 0">
    <flag contact="disable"/>
  </option>
  <size nuserdata="0"/>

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
    <light name="key" pos="0.5 -1.5 4" dir="0 0.3 -1" diffuse="0.6 0.6 0.6" castshadow="true"/>
    <!-- The third size is the rendering grid of the plane: coarse, as software GL pays per quad. -->
    <geom name="floor" type="plane" pos="0 0 -0.3" size="3 3 0.75" material="floor"/>
    <camera name="top" pos="0.3 0.5 4.6" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="oblique" pos="0.3 -1.9 3.2" xyaxes="1 0 0 0 0.788 0.616" fovy="50"/>

    <body name="rotor1" pos="0 0 -0.12">
      <joint name="gamma1" type="hinge" axis="0 0 1" armature="2" damping="0"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <geom name="rotor1" type="cylinder" size="0.16 0.05" material="rotor"/>
      <!-- The dial: across the link at rest, so that it turns against the link by q1 − γ1. -->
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
