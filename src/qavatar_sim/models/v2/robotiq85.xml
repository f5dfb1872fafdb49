<!-- Task version 2's model (the task-v2 tag), kept unchanged but for the robot_v2 class so that
     one version-2 difference at a time can be switched on (env.gripper_model / env.door_model: v2;
     src/qavatar_sim/README.md, "Version-2 factors"). -->
<!-- Robotiq-85-style adaptive gripper (bodies, mounted in the flange frame, z out of the
     flange), primitive geometry. Per side three hinge joints about the flange x axis: outer
     knuckle (the driver on the left), inner knuckle (a parallel link) and inner finger. The
     equalities in robotiq85_actuators.xml couple all six to the left outer knuckle angle
     theta in [0 open, 0.8 closed]: outer and inner knuckles follow +theta, the fingers -theta,
     so each fingertip pad stays parallel (a parallelogram linkage). The right side mirrors the
     left (axes -x). Fingertip pads: ~0.042 m from the centre open, ~0.009 m closed.
     Total mass ~0.9 kg. "grip_site" sits between the pads. -->
<mujoco>
  <body name="robotiq_base" pos="0 0 0" childclass="robot_v2">
    <inertial pos="0 0 0.035" mass="0.636" diaginertia="6.0e-4 5.0e-4 4.0e-4"/>
    <geom name="robotiq_coupler" type="cylinder" pos="0 0 0.006" size="0.038 0.006" material="rubber"/>
    <geom name="robotiq_base_geom" type="box" pos="0 0 0.04" size="0.03 0.045 0.028" material="rubber"/>
    <site name="grip_site" pos="0 0 0.145" size="0.008" rgba="1 0.2 0.2 0.6" group="2"/>
    <!-- left side (+y) -->
    <body name="robotiq_left_outer_knuckle" pos="0 0.03 0.068">
      <inertial pos="0 0.015 0.022" mass="0.02" diaginertia="5e-6 5e-6 1e-6"/>
      <joint name="robotiq_left_outer_knuckle" type="hinge" axis="1 0 0" range="0 0.8" damping="0.05" armature="0.002"/>
      <geom name="robotiq_left_outer_knuckle_geom" type="capsule" fromto="0 0 0 0 0.03 0.045" size="0.008" material="metal"/>
      <body name="robotiq_left_inner_finger" pos="0 0.03 0.045">
        <inertial pos="0 -0.008 0.022" mass="0.03" diaginertia="6e-6 6e-6 1e-6"/>
        <joint name="robotiq_left_inner_finger" type="hinge" axis="1 0 0" range="-0.8 0" damping="0.05" armature="0.002"/>
        <geom name="robotiq_left_finger_geom" type="box" pos="0 -0.004 0.02" size="0.011 0.004 0.022" material="metal"/>
        <geom name="robotiq_left_pad_geom" type="box" pos="0 -0.011 0.03" size="0.011 0.003 0.0125"
              material="rubber" friction="2 0.05 0.0001"/>
      </body>
    </body>
    <body name="robotiq_left_inner_knuckle" pos="0 0.013 0.078">
      <inertial pos="0 0.015 0.022" mass="0.02" diaginertia="5e-6 5e-6 1e-6"/>
      <joint name="robotiq_left_inner_knuckle" type="hinge" axis="1 0 0" range="0 0.8" damping="0.05" armature="0.002"/>
      <geom name="robotiq_left_inner_knuckle_geom" class="visual" type="capsule" fromto="0 0 0 0 0.03 0.045"
            size="0.006" material="rubber"/>
    </body>
    <!-- right side (-y), mirrored -->
    <body name="robotiq_right_outer_knuckle" pos="0 -0.03 0.068">
      <inertial pos="0 -0.015 0.022" mass="0.02" diaginertia="5e-6 5e-6 1e-6"/>
      <joint name="robotiq_right_outer_knuckle" type="hinge" axis="-1 0 0" range="0 0.8" damping="0.05" armature="0.002"/>
      <geom name="robotiq_right_outer_knuckle_geom" type="capsule" fromto="0 0 0 0 -0.03 0.045" size="0.008" material="metal"/>
      <body name="robotiq_right_inner_finger" pos="0 -0.03 0.045">
        <inertial pos="0 0.008 0.022" mass="0.03" diaginertia="6e-6 6e-6 1e-6"/>
        <joint name="robotiq_right_inner_finger" type="hinge" axis="-1 0 0" range="-0.8 0" damping="0.05" armature="0.002"/>
        <geom name="robotiq_right_finger_geom" type="box" pos="0 0.004 0.02" size="0.011 0.004 0.022" material="metal"/>
        <geom name="robotiq_right_pad_geom" type="box" pos="0 0.011 0.03" size="0.011 0.003 0.0125"
              material="rubber" friction="2 0.05 0.0001"/>
      </body>
    </body>
    <body name="robotiq_right_inner_knuckle" pos="0 -0.013 0.078">
      <inertial pos="0 -0.015 0.022" mass="0.02" diaginertia="5e-6 5e-6 1e-6"/>
      <joint name="robotiq_right_inner_knuckle" type="hinge" axis="-1 0 0" range="0 0.8" damping="0.05" armature="0.002"/>
      <geom name="robotiq_right_inner_knuckle_geom" class="visual" type="capsule" fromto="0 0 0 0 -0.03 0.045"
            size="0.006" material="rubber"/>
    </body>
  </body>
</mujoco>
