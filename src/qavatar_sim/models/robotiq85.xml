<!-- Robotiq 85 gripper as robosuite v1.3.1's robotiq_gripper_85.xml builds it
     (robosuite_v131.md section 3), mounted in the flange frame (z out of the flange), with
     primitive geometry in place of the meshes. Six hinges about local x, in robosuite's order:
     finger_joint (left outer knuckle, driven), left inner finger, left inner knuckle, right
     outer knuckle (driven), right inner finger, right inner knuckle. The left outer and inner
     knuckles are turned 180 deg about z, so positive angles close both sides. Masses: adapter
     0.01, outer knuckles 0.0311, inner fingers 0.0156, inner knuckles 0.0271 (0.158 kg in all).
     The passive joints are coupled to the driven ones only by the two soft fixed tendons of
     robotiq85_actuators.xml, as in robosuite. Stability (our choice, robosuite_v131.md section 3
     warns of it): with robosuite's zero damping and 1e-5-scale inertias, the undamped kp-20
     servos and the tendon springs oscillated through the limits (+-14 rad/s after 5 s at a
     zero action) and moved the soft-held arm by 0.04 rad; every gripper joint gets armature
     0.002 and damping 0.2 (about critical for the servo), after which the fingers settle within
     5 control steps and the arm stays within 0.001 rad (test_robosuite_facts measures that the
     arm's response equals that with a rigid gripper). Fingertip boxes and the outer
     links use solref 0.01 0.25, the pads and inner knuckles MuJoCo's defaults.
     "grip_site" is robosuite's: 0.145 from the hand. -->
<mujoco>
  <body name="robotiq_base" pos="0 0 0" childclass="robot">
    <inertial pos="0 0 0" mass="0.01" diaginertia="1e-5 1e-5 1e-5"/>
    <site name="ft_frame" pos="0 0 0" size="0.01" rgba="0 0 1 0.3" group="3"/>
    <geom name="robotiq_coupler" type="cylinder" pos="0 0 0.006" size="0.038 0.006" material="rubber"/>
    <geom name="robotiq_base_geom" type="box" pos="0 0 0.03" size="0.02 0.045 0.024" material="rubber"/>
    <site name="grip_site" pos="0 0 0.145" quat="0.70710678 0 0 -0.70710678" size="0.008"
          rgba="1 0.2 0.2 0.6" group="2"/>
    <!-- left side (-y), turned 180 deg about z -->
    <body name="robotiq_left_outer_knuckle" pos="0 -0.0306011 0.054904" quat="0 0 0 1">
      <inertial pos="0 0.019 0.021" mass="0.0311" diaginertia="1.2e-5 1.0e-5 3e-6"/>
      <joint name="robotiq_finger_joint" type="hinge" axis="1 0 0" range="0 0.8" armature="0.002" damping="0.2"/>
      <geom name="robotiq_left_outer_geom" type="capsule" fromto="0 0 0 0 0.0376 0.043" size="0.007"
            solref="0.01 0.25" material="metal"/>
      <body name="robotiq_left_inner_finger" pos="0 0.0376 0.043">
        <inertial pos="0 -0.015 0.03" mass="0.0156" diaginertia="5e-6 4e-6 2e-6"/>
        <joint name="robotiq_left_inner_finger" type="hinge" axis="1 0 0" range="-0.8757 0.8757"
               armature="0.002" damping="0.2"/>
        <geom name="robotiq_left_fingertip" type="box" pos="0 -0.0220203 0.03242"
              size="0.011 0.003175 0.01875" solref="0.01 0.25" material="metal"/>
        <geom name="robotiq_left_pad" type="box" pos="0 -0.0245203 0.03242" size="0.010 0.001 0.01675"
              material="rubber"/>
      </body>
    </body>
    <body name="robotiq_left_inner_knuckle" pos="0 -0.0127 0.06142" quat="0 0 0 1">
      <inertial pos="0 0.019 0.021" mass="0.0271" diaginertia="1.0e-5 9e-6 2e-6"/>
      <joint name="robotiq_left_inner_knuckle" type="hinge" axis="1 0 0" range="0 0.8757"
             armature="0.002" damping="0.2"/>
      <geom name="robotiq_left_inner_knuckle_geom" type="capsule" fromto="0 0 0 0 0.037 0.042"
            size="0.006" material="rubber"/>
    </body>
    <!-- right side (+y) -->
    <body name="robotiq_right_outer_knuckle" pos="0 0.0306011 0.054904">
      <inertial pos="0 0.019 0.021" mass="0.0311" diaginertia="1.2e-5 1.0e-5 3e-6"/>
      <joint name="robotiq_right_outer_knuckle" type="hinge" axis="1 0 0" range="0 0.8" armature="0.002" damping="0.2"/>
      <geom name="robotiq_right_outer_geom" type="capsule" fromto="0 0 0 0 0.0376 0.043" size="0.007"
            solref="0.01 0.25" material="metal"/>
      <body name="robotiq_right_inner_finger" pos="0 0.0376 0.043">
        <inertial pos="0 -0.015 0.03" mass="0.0156" diaginertia="5e-6 4e-6 2e-6"/>
        <joint name="robotiq_right_inner_finger" type="hinge" axis="1 0 0" range="-0.8757 0.8757"
               armature="0.002" damping="0.2"/>
        <geom name="robotiq_right_fingertip" type="box" pos="0 -0.0220203 0.03242"
              size="0.011 0.003175 0.01875" solref="0.01 0.25" material="metal"/>
        <geom name="robotiq_right_pad" type="box" pos="0 -0.0245203 0.03242" size="0.010 0.001 0.01675"
              material="rubber"/>
      </body>
    </body>
    <body name="robotiq_right_inner_knuckle" pos="0 0.0127 0.06142">
      <inertial pos="0 0.019 0.021" mass="0.0271" diaginertia="1.0e-5 9e-6 2e-6"/>
      <joint name="robotiq_right_inner_knuckle" type="hinge" axis="1 0 0" range="0 0.8757"
             armature="0.002" damping="0.2"/>
      <geom name="robotiq_right_inner_knuckle_geom" type="capsule" fromto="0 0 0 0 0.037 0.042"
            size="0.006" material="rubber"/>
    </body>
  </body>
</mujoco>
