<!--
  A second astropark robot, to show how to bring your own: a compact planar dual-arm astronaut.
  Torso 62.0 kg; per arm: upper arm 0.32 m / 3.8 kg, forearm 0.3 m / 3.0 kg, hand 0.1 m / 0.9 kg
  (a longer, heavier hand than the built-in robot's); shoulders 0.22 m either side; elbow limit
  2.7 rad; passive wrist 180 N m/rad. astropark scales every mass to scenario.mass_kg, adds the
  controller's sensors (this file has none), and computes s_max from this geometry and
  robot.initial_elbow_flexion_rad (see compact_astronaut.toml).
  Required names: body torso; joints torso_x, torso_y, torso_yaw, shoulder_/elbow_/wrist_left|right;
  sites hand_tip_left|right, torso_front; motors shoulder_/elbow_left|right_motor.
-->
<mujoco model="compact_astronaut">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="1e-05" integrator="Euler" gravity="0 0 0">
    <flag contact="disable" gravity="disable"/>
  </option>
  <visual>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
  </visual>
  <worldbody>
    <light name="top_light" pos="0 0 3" dir="0 0 -1" diffuse="0.5 0.5 0.5"/>
    <geom name="wall_plate" type="box" size="0.01 1.0 0.5" pos="0.81 0 0" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 0.4"/>
    <site name="wall_surface" pos="0.8 0 0" size="0.005"/>
    <body name="torso" pos="0 0 0">
      <joint name="torso_x" type="slide" axis="1 0 0"/>
      <joint name="torso_y" type="slide" axis="0 1 0"/>
      <joint name="torso_yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="62.0" diaginertia="2.6 2.2 1.0"/>
      <geom name="torso_geom" type="box" size="0.11 0.2 0.3" contype="0" conaffinity="0" rgba="0.85 0.85 0.9 1"/>
      <site name="torso_center" pos="0 0 0" size="0.01"/>
      <site name="torso_front" pos="0.11 0 0" size="0.01"/>
      <body name="upper_arm_left" pos="0 0.22 0">
        <joint name="shoulder_left" type="hinge" axis="0 0 1" range="-1.5708 1.5708" damping="0.05"/>
        <inertial pos="0.16 0 0" mass="3.8" diaginertia="0.0038475 0.0343504 0.0343504"/>
        <geom name="upper_arm_left_geom" type="capsule" fromto="0 0 0 0.32 0 0" size="0.045" contype="0" conaffinity="0"/>
        <body name="forearm_left" pos="0.32 0 0">
          <joint name="elbow_left" type="hinge" axis="0 0 1" range="-2.7 0" damping="0.05"/>
          <inertial pos="0.15 0 0" mass="3.0" diaginertia="0.0024 0.0237 0.0237"/>
          <geom name="forearm_left_geom" type="capsule" fromto="0 0 0 0.3 0 0" size="0.04" contype="0" conaffinity="0"/>
          <body name="hand_left" pos="0.3 0 0">
            <joint name="wrist_left" type="hinge" axis="0 0 1" range="-1.5708 1.5708" stiffness="180" damping="0.5"/>
            <inertial pos="0.05 0 0" mass="0.9" diaginertia="0.000405 0.0009525 0.0009525"/>
            <geom name="hand_left_geom" type="box" size="0.05 0.03 0.05" pos="0.05 0 0" contype="0" conaffinity="0"/>
            <site name="hand_tip_left" pos="0.1 0 0" size="0.008"/>
          </body>
        </body>
      </body>
      <body name="upper_arm_right" pos="0 -0.22 0">
        <joint name="shoulder_right" type="hinge" axis="0 0 1" range="-1.5708 1.5708" damping="0.05"/>
        <inertial pos="0.16 0 0" mass="3.8" diaginertia="0.0038475 0.0343504 0.0343504"/>
        <geom name="upper_arm_right_geom" type="capsule" fromto="0 0 0 0.32 0 0" size="0.045" contype="0" conaffinity="0"/>
        <body name="forearm_right" pos="0.32 0 0">
          <joint name="elbow_right" type="hinge" axis="0 0 1" range="0 2.7" damping="0.05"/>
          <inertial pos="0.15 0 0" mass="3.0" diaginertia="0.0024 0.0237 0.0237"/>
          <geom name="forearm_right_geom" type="capsule" fromto="0 0 0 0.3 0 0" size="0.04" contype="0" conaffinity="0"/>
          <body name="hand_right" pos="0.3 0 0">
            <joint name="wrist_right" type="hinge" axis="0 0 1" range="-1.5708 1.5708" stiffness="180" damping="0.5"/>
            <inertial pos="0.05 0 0" mass="0.9" diaginertia="0.000405 0.0009525 0.0009525"/>
            <geom name="hand_right_geom" type="box" size="0.05 0.03 0.05" pos="0.05 0 0" contype="0" conaffinity="0"/>
            <site name="hand_tip_right" pos="0.1 0 0" size="0.008"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder_left_motor" joint="shoulder_left" gear="1"/>
    <motor name="elbow_left_motor" joint="elbow_left" gear="1"/>
    <motor name="shoulder_right_motor" joint="shoulder_right" gear="1"/>
    <motor name="elbow_right_motor" joint="elbow_right" gear="1"/>
  </actuator>
  <!-- compliant palms, the same pads as the built-in robot's (astropark.control.palm) -->
  <custom>
    <numeric name="palm_stiffness_n_per_m" data="1500"/>
    <numeric name="palm_damping_n_s_per_m2" data="10000"/>
    <numeric name="palm_travel_m" data="0.03"/>
  </custom>
</mujoco>
