<!-- Task version 2's model (the task-v2 tag), kept unchanged but for the robot_v2 class so that
     one version-2 difference at a time can be switched on (env.gripper_model / env.door_model: v2;
     src/qavatar_sim/README.md, "Version-2 factors"). -->
<!-- One actuator drives the six Robotiq joints: a position servo on the left outer knuckle
     (rad), and joint equalities q_j = c * theta that make the other five follow. -->
<mujoco>
  <equality>
    <joint name="robotiq_couple_right_outer" joint1="robotiq_right_outer_knuckle" joint2="robotiq_left_outer_knuckle" polycoef="0 1 0 0 0"/>
    <joint name="robotiq_couple_left_inner" joint1="robotiq_left_inner_knuckle" joint2="robotiq_left_outer_knuckle" polycoef="0 1 0 0 0"/>
    <joint name="robotiq_couple_right_inner" joint1="robotiq_right_inner_knuckle" joint2="robotiq_left_outer_knuckle" polycoef="0 1 0 0 0"/>
    <joint name="robotiq_couple_left_finger" joint1="robotiq_left_inner_finger" joint2="robotiq_left_outer_knuckle" polycoef="0 -1 0 0 0"/>
    <joint name="robotiq_couple_right_finger" joint1="robotiq_right_inner_finger" joint2="robotiq_left_outer_knuckle" polycoef="0 -1 0 0 0"/>
  </equality>
  <actuator>
    <position name="robotiq_servo" joint="robotiq_left_outer_knuckle" kp="5" ctrllimited="true"
              ctrlrange="0 0.8" forcelimited="true" forcerange="-2 2"/>
  </actuator>
</mujoco>
