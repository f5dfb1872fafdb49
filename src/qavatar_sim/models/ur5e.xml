<!-- Universal Robots UR5e as robosuite v1.3.1 builds it (robosuite_v131.md section 4): its body
     chain, inertials, joint ranges, damping 0.001 and frictionloss 0.01 (the robot XML's own,
     kept by robosuite), armature 5/(i+1), torque motors +-150 / +-28 N m. ur5e_flange is
     robosuite's right_hand (0.098 along wrist_3 y, turned -90 deg about x): z out of the
     flange, where ${eef_bodies} is mounted. The base body is fixed and massless (robosuite's).
     Collision geometry is primitive (robosuite's arm meshes are not ours): capsules and
     cylinders around the links, plus robosuite's one extra box on wrist_3. The arm collides
     with itself except the pairs excluded below. Variables: ${base_pos}, ${eef_bodies}. -->
<mujoco>
  <worldbody>
    <body name="ur5e_base" pos="${base_pos}" childclass="robot">
      <geom name="ur5e_base_geom" type="cylinder" pos="0 0 0.04" size="0.075 0.04" material="ur_grey"/>
      <body name="ur5e_shoulder" pos="0 0 0.163">
        <inertial pos="0 0 0" mass="3.7" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="ur5e_shoulder_pan" type="hinge" axis="0 0 1" range="-6.28319 6.28319"
               damping="0.001" frictionloss="0.01" armature="5.0"/>
        <geom name="ur5e_shoulder_geom" type="cylinder" fromto="0 0 -0.08 0 0 0.06" size="0.06" material="ur_blue"/>
        <geom name="ur5e_shoulder_cap" type="cylinder" fromto="0 0.03 0 0 0.15 0" size="0.06" material="ur_blue"/>
        <body name="ur5e_upper_arm" pos="0 0.138 0" quat="0.70710678 0 0.70710678 0">
          <inertial pos="0 0 0.2125" mass="8.393" diaginertia="0.133886 0.133886 0.0151074"/>
          <joint name="ur5e_shoulder_lift" type="hinge" axis="0 1 0" range="-6.28319 6.28319"
                 damping="0.001" frictionloss="0.01" armature="2.5"/>
          <geom name="ur5e_upper_arm_geom" type="capsule" fromto="0 0 0.07 0 0 0.38" size="0.054" material="ur_grey"/>
          <geom name="ur5e_elbow_cap" type="cylinder" fromto="0 0.0 0.425 0 -0.12 0.425" size="0.055" material="ur_blue"/>
          <body name="ur5e_forearm" pos="0 -0.131 0.425">
            <inertial pos="0 0 0.196" mass="2.275" diaginertia="0.0311796 0.0311796 0.004095"/>
            <joint name="ur5e_elbow" type="hinge" axis="0 1 0" range="-3.14159 3.14159"
                   damping="0.001" frictionloss="0.01" armature="1.6666667"/>
            <geom name="ur5e_forearm_geom" type="capsule" fromto="0 0 0.06 0 0 0.35" size="0.042" material="ur_grey"/>
            <body name="ur5e_wrist_1" pos="0 0 0.392" quat="0.70710678 0 0.70710678 0">
              <inertial pos="0 0.127 0" mass="1.219" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <joint name="ur5e_wrist_1" type="hinge" axis="0 1 0" range="-6.28319 6.28319"
                     damping="0.001" frictionloss="0.01" armature="1.25"/>
              <geom name="ur5e_wrist_1_geom" type="cylinder" fromto="0 -0.04 0 0 0.09 0" size="0.043" material="ur_blue"/>
              <body name="ur5e_wrist_2" pos="0 0.127 0">
                <inertial pos="0 0 0.1" mass="1.219" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="ur5e_wrist_2" type="hinge" axis="0 0 1" range="-6.28319 6.28319"
                       damping="0.001" frictionloss="0.01" armature="1.0"/>
                <geom name="ur5e_wrist_2_geom" type="cylinder" fromto="0 0 -0.04 0 0 0.06" size="0.043" material="ur_blue"/>
                <body name="ur5e_wrist_3" pos="0 0 0.1">
                  <!-- principal axes turned +90 deg about z -->
                  <inertial pos="0 0.0771683 0" quat="0.70710678 0 0 0.70710678" mass="0.1889"
                            diaginertia="1.32134e-4 9.90863e-5 9.90863e-5"/>
                  <joint name="ur5e_wrist_3" type="hinge" axis="0 1 0" range="-6.28319 6.28319"
                         damping="0.001" frictionloss="0.01" armature="0.8333333"/>
                  <geom name="ur5e_wrist_3_geom" type="cylinder" fromto="0 -0.04 0 0 0.085 0" size="0.043" material="ur_grey"/>
                  <geom name="ur5e_wrist_3_box" type="box" pos="0 0.09 0" size="0.005 0.005 0.005" material="ur_grey"/>
                  <body name="ur5e_flange" pos="0 0.098 0" quat="0.70710678 -0.70710678 0 0">
                    <site name="flange" pos="0 0 0" size="0.005" rgba="1 0 0 0.5" group="3"/>
                    ${eef_bodies}
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <!-- the base is welded to the world, so MuJoCo's parent-child filter does not cover it: our
         base cylinder and shoulder cylinder overlap at the joint at every angle -->
    <exclude body1="ur5e_base" body2="ur5e_shoulder"/>
  </contact>
  <actuator>
    <motor name="ur5e_shoulder_pan_motor" joint="ur5e_shoulder_pan" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="ur5e_shoulder_lift_motor" joint="ur5e_shoulder_lift" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="ur5e_elbow_motor" joint="ur5e_elbow" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="ur5e_wrist_1_motor" joint="ur5e_wrist_1" ctrllimited="true" ctrlrange="-28 28"/>
    <motor name="ur5e_wrist_2_motor" joint="ur5e_wrist_2" ctrllimited="true" ctrlrange="-28 28"/>
    <motor name="ur5e_wrist_3_motor" joint="ur5e_wrist_3" ctrllimited="true" ctrlrange="-28 28"/>
  </actuator>
</mujoco>
