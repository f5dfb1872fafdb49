<!-- The Robotiq 85's actuation as robosuite v1.3.1 has it: two position servos (kp 20, no kv,
     no force limit, ctrl 0..0.8 rad) on the two outer knuckles, fed the same command
     (0.4 + 0.4 c), and per side one fixed tendon (+1 outer knuckle, -3 inner finger, +1 inner
     knuckle; stiffness 0.4, springlength 0.001) with its range not enforced (MuJoCo 2.1 under
     robosuite ignored it). No equality constraints. Our primitive links would touch each other
     where robosuite's meshes do not: the gripper's own links do not collide with each other. -->
<mujoco>
  <contact>
    <exclude body1="robotiq_left_outer_knuckle" body2="robotiq_left_inner_knuckle"/>
    <exclude body1="robotiq_left_inner_finger" body2="robotiq_left_inner_knuckle"/>
    <exclude body1="robotiq_right_outer_knuckle" body2="robotiq_right_inner_knuckle"/>
    <exclude body1="robotiq_right_inner_finger" body2="robotiq_right_inner_knuckle"/>
    <exclude body1="robotiq_left_inner_finger" body2="robotiq_right_inner_finger"/>
    <exclude body1="robotiq_base" body2="robotiq_left_inner_finger"/>
    <exclude body1="robotiq_base" body2="robotiq_right_inner_finger"/>
  </contact>
  <tendon>
    <fixed name="robotiq_left_coupling" stiffness="0.4" springlength="0.001">
      <joint joint="robotiq_finger_joint" coef="1"/>
      <joint joint="robotiq_left_inner_finger" coef="-3"/>
      <joint joint="robotiq_left_inner_knuckle" coef="1"/>
    </fixed>
    <fixed name="robotiq_right_coupling" stiffness="0.4" springlength="0.001">
      <joint joint="robotiq_right_outer_knuckle" coef="1"/>
      <joint joint="robotiq_right_inner_finger" coef="-3"/>
      <joint joint="robotiq_right_inner_knuckle" coef="1"/>
    </fixed>
  </tendon>
  <actuator>
    <position name="robotiq_finger_1" joint="robotiq_finger_joint" kp="20" ctrllimited="true"
              ctrlrange="0 0.8"/>
    <position name="robotiq_finger_2" joint="robotiq_right_outer_knuckle" kp="20" ctrllimited="true"
              ctrlrange="0 0.8"/>
  </actuator>
</mujoco>
