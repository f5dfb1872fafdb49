<!-- Task version 2's model (the task-v2 tag), kept unchanged but for the robot_v2 class so that
     one version-2 difference at a time can be switched on (env.gripper_model / env.door_model: v2;
     src/qavatar_sim/README.md, "Version-2 factors"). -->
<!-- One position servo per Panda finger (m); the gripper controller drives both to the same
     opening (finger 2 with the negative sign). -->
<mujoco>
  <actuator>
    <position name="panda_finger1_servo" joint="panda_finger_joint1" kp="200" ctrllimited="true"
              ctrlrange="0 0.04" forcelimited="true" forcerange="-20 20"/>
    <position name="panda_finger2_servo" joint="panda_finger_joint2" kp="200" ctrllimited="true"
              ctrlrange="-0.04 0" forcelimited="true" forcerange="-20 20"/>
  </actuator>
</mujoco>
