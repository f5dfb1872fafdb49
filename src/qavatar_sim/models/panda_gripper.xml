<!-- Panda gripper as robosuite v1.3.1's panda_gripper.xml builds it (robosuite_v131.md
     section 3), mounted in panda_hand's frame. The gripper body (0.3 kg, COM 0.17 along the
     hand's z, robosuite's large diagonal inertia) carries two fingers at z 0.0524 (0.1 kg each)
     that slide along the hand's +y: finger 1 on 0 (closed)..0.04 (open), finger 2 on
     -0.04..0, damping 100, armature 1, frictionloss 1; each carries a 0.01 kg pad-tip body
     whose pad box (friction 2, solref 0.01 0.5) faces the other finger. The finger bodies'
     collision boxes stand in for robosuite's finger meshes (contype 0: they touch objects
     only, condim 4). The hand box stands in for the hand mesh. grip_site 0.097 from the hand.
     Actuation: panda_gripper_actuators.xml. -->
<mujoco>
  <geom name="panda_hand_geom" type="box" pos="0 0 0.03" size="0.025 0.095 0.028" material="panda_white"/>
  <geom name="panda_hand_cap" type="cylinder" pos="0 0 0.004" size="0.04 0.004" material="panda_dark"/>
  <body name="panda_gripper" pos="0 0 0" quat="0.70710678 0 0 -0.70710678" childclass="robot">
    <inertial pos="0 0 0.17" mass="0.3" diaginertia="0.09 0.07 0.05"/>
    <site name="grip_site" pos="0 0 0.097" size="0.008" rgba="1 0.2 0.2 0.6" group="2"/>
    <body name="panda_leftfinger" pos="0 0 0.0524" quat="0.70710678 0 0 0.70710678">
      <inertial pos="0 0 0.05" mass="0.1" diaginertia="0.01 0.01 0.005"/>
      <joint name="panda_finger_joint1" type="slide" axis="0 1 0" range="0 0.04" damping="100"
             armature="1" frictionloss="1"/>
      <geom name="panda_leftfinger_geom" type="box" pos="0 0.01 0.027" size="0.01 0.01 0.027"
            contype="0" conaffinity="1" condim="4" solref="0.02 1" material="panda_dark"/>
      <body name="panda_leftfinger_tip" pos="0 0.0085 0.056">
        <inertial pos="0 0 0" mass="0.01" diaginertia="0.01 0.01 0.01"/>
        <geom name="panda_leftfinger_pad" type="box" pos="0 -0.005 -0.015" size="0.008 0.004 0.008"
              solref="0.01 0.5" friction="2 0.05 0.0001" material="rubber"/>
      </body>
    </body>
    <body name="panda_rightfinger" pos="0 0 0.0524" quat="0.70710678 0 0 0.70710678">
      <inertial pos="0 0 0.05" mass="0.1" diaginertia="0.01 0.01 0.005"/>
      <joint name="panda_finger_joint2" type="slide" axis="0 1 0" range="-0.04 0" damping="100"
             armature="1" frictionloss="1"/>
      <geom name="panda_rightfinger_geom" type="box" pos="0 -0.01 0.027" size="0.01 0.01 0.027"
            contype="0" conaffinity="1" condim="4" solref="0.02 1" material="panda_dark"/>
      <body name="panda_rightfinger_tip" pos="0 -0.0085 0.056">
        <inertial pos="0 0 0" mass="0.01" diaginertia="0.01 0.01 0.01"/>
        <geom name="panda_rightfinger_pad" type="box" pos="0 0.005 -0.015" size="0.008 0.004 0.008"
              solref="0.01 0.5" friction="2 0.05 0.0001" material="rubber"/>
      </body>
    </body>
  </body>
</mujoco>
