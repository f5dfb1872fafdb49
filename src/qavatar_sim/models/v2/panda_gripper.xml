<!-- Task version 2's model (the task-v2 tag), kept unchanged but for the robot_v2 class so that
     one version-2 difference at a time can be switched on (env.gripper_model / env.door_model: v2;
     src/qavatar_sim/README.md, "Version-2 factors"). -->
<!-- Panda two-finger parallel gripper (bodies, mounted in panda_hand's frame): two slide
     joints along the hand's +y with robosuite's signs: finger 1 runs 0 (closed) to 0.04 (open),
     finger 2 runs -0.04 (open) to 0 (closed), fingers at z = 0.0584 from the hand, 0.015 kg
     each. "grip_site" sits between the fingertips. Actuation: panda_gripper_actuators.xml. -->
<mujoco>
  <geom name="panda_hand_geom" type="box" pos="0 0 0.03" size="0.025 0.095 0.028" material="panda_white"/>
  <geom name="panda_hand_cap" type="cylinder" pos="0 0 0.004" size="0.04 0.004" material="panda_dark"/>
  <site name="grip_site" pos="0 0 0.1" size="0.008" rgba="1 0.2 0.2 0.6" group="2"/>
  <body name="panda_leftfinger" pos="0 0 0.0584" childclass="robot_v2">
    <inertial pos="0 0.01 0.027" mass="0.015" diaginertia="2.4e-6 2.4e-6 1.0e-6"/>
    <joint name="panda_finger_joint1" type="slide" axis="0 1 0" range="0 0.04" damping="2" armature="0.01"/>
    <geom name="panda_leftfinger_geom" type="box" pos="0 0.01 0.027" size="0.01 0.01 0.027"
          material="panda_dark" friction="2 0.05 0.0001"/>
  </body>
  <body name="panda_rightfinger" pos="0 0 0.0584" childclass="robot_v2">
    <inertial pos="0 -0.01 0.027" mass="0.015" diaginertia="2.4e-6 2.4e-6 1.0e-6"/>
    <joint name="panda_finger_joint2" type="slide" axis="0 1 0" range="-0.04 0" damping="2" armature="0.01"/>
    <geom name="panda_rightfinger_geom" type="box" pos="0 -0.01 0.027" size="0.01 0.01 0.027"
          material="panda_dark" friction="2 0.05 0.0001"/>
  </body>
</mujoco>
