<!-- The Panda gripper's two position servos (robosuite's panda_gripper.xml): kp 1000, force
     limited to +-20 N; finger 1 on 0..0.04, finger 2 on -0.04..0. The gripper controller
     drives finger 1 to 0.02 + 0.02 c1 and finger 2 to -0.02 + 0.02 c2 with c1 = -c, c2 = c. -->
<mujoco>
  <actuator>
    <position name="panda_finger1_servo" joint="panda_finger_joint1" kp="1000" ctrllimited="true"
              ctrlrange="0 0.04" forcelimited="true" forcerange="-20 20"/>
    <position name="panda_finger2_servo" joint="panda_finger_joint2" kp="1000" ctrllimited="true"
              ctrlrange="-0.04 0" forcelimited="true" forcerange="-20 20"/>
  </actuator>
</mujoco>
