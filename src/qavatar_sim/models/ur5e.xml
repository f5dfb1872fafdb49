<!-- Universal Robots UR5e, 6 revolute joints, written from the published body frames
     (tasks_and_robots.md section 6). The offsets are the standard-DH values (d1 0.1625,
     a2 0.425, a3 0.3922, d4 0.1333 = 0.138 - 0.131 + 0.1263, d5 0.0997, d6 0.0996), each within
     0.8 mm of the rounded ROS-Industrial offsets of the table, so FK matches the DH chain. The
     base frame is the DH base turned by pi about z (the ROS-Industrial convention): at zero
     joint angles the arm points along +x. Masses/COM/inertias: published values. Joint damping
     0.1, frictionloss 0.1, armature 5/(i+1) (robosuite). Variables: ${base_pos}, ${pedestal_pos},
     ${pedestal_size}, ${eef_bodies} (mounted on ur5e_flange, z out of the flange). -->
<mujoco>
  <worldbody>
    <geom name="pedestal" class="object" type="cylinder" pos="${pedestal_pos}" size="${pedestal_size}"
          material="pedestal"/>
    <body name="ur5e_base" pos="${base_pos}" childclass="robot">
      <inertial pos="0 0 0" mass="4.0" diaginertia="0.00443 0.00443 0.0072"/>
      <geom name="ur5e_base_geom" type="cylinder" pos="0 0 0.04" size="0.075 0.04" material="ur_grey"/>
      <body name="ur5e_shoulder" pos="0 0 0.1625">
        <inertial pos="0 0 0" mass="3.7" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="ur5e_shoulder_pan" type="hinge" axis="0 0 1" range="-6.2831853 6.2831853"
               damping="0.1" frictionloss="0.1" armature="5.0"/>
        <geom name="ur5e_shoulder_geom" type="cylinder" fromto="0 0 -0.08 0 0 0.06" size="0.06" material="ur_blue"/>
        <geom name="ur5e_shoulder_cap" type="cylinder" fromto="0 0.03 0 0 0.15 0" size="0.06" material="ur_blue"/>
        <body name="ur5e_upper_arm" pos="0 0.138 0" quat="0.70710678 0 0.70710678 0">
          <inertial pos="0 0 0.2125" mass="8.393" diaginertia="0.133886 0.133886 0.0151074"/>
          <joint name="ur5e_shoulder_lift" type="hinge" axis="0 1 0" range="-6.2831853 6.2831853"
                 damping="0.1" frictionloss="0.1" armature="2.5"/>
          <geom name="ur5e_upper_arm_geom" type="capsule" fromto="0 0 0.07 0 0 0.38" size="0.054" material="ur_grey"/>
          <geom name="ur5e_elbow_cap" type="cylinder" fromto="0 0.0 0.425 0 -0.12 0.425" size="0.055" material="ur_blue"/>
          <body name="ur5e_forearm" pos="0 -0.131 0.425">
            <inertial pos="0 0 0.196" mass="2.275" diaginertia="0.0311796 0.0311796 0.004095"/>
            <joint name="ur5e_elbow" type="hinge" axis="0 1 0" range="-3.1415927 3.1415927"
                   damping="0.1" frictionloss="0.1" armature="1.6666667"/>
            <geom name="ur5e_forearm_geom" type="capsule" fromto="0 0 0.06 0 0 0.35" size="0.042" material="ur_grey"/>
            <body name="ur5e_wrist_1" pos="0 0 0.3922" quat="0.70710678 0 0.70710678 0">
              <inertial pos="0 0.127 0" mass="1.219" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <joint name="ur5e_wrist_1" type="hinge" axis="0 1 0" range="-6.2831853 6.2831853"
                     damping="0.1" frictionloss="0.1" armature="1.25"/>
              <geom name="ur5e_wrist_1_geom" type="cylinder" fromto="0 -0.04 0 0 0.09 0" size="0.043" material="ur_blue"/>
              <body name="ur5e_wrist_2" pos="0 0.1263 0">
                <inertial pos="0 0 0.1" mass="1.219" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="ur5e_wrist_2" type="hinge" axis="0 0 1" range="-6.2831853 6.2831853"
                       damping="0.1" frictionloss="0.1" armature="1.0"/>
                <geom name="ur5e_wrist_2_geom" type="cylinder" fromto="0 0 -0.04 0 0 0.06" size="0.043" material="ur_blue"/>
                <body name="ur5e_wrist_3" pos="0 0 0.0997">
                  <inertial pos="0 0.0772 0" mass="0.1889" diaginertia="1.32134e-4 9.90863e-5 9.90863e-5"/>
                  <joint name="ur5e_wrist_3" type="hinge" axis="0 1 0" range="-6.2831853 6.2831853"
                         damping="0.1" frictionloss="0.1" armature="0.8333333"/>
                  <geom name="ur5e_wrist_3_geom" type="cylinder" fromto="0 -0.04 0 0 0.09 0" size="0.043" material="ur_grey"/>
                  <!-- tool flange: 0.0996 along wrist_3 y, turned -90 deg about x (flange z = wrist_3 y) -->
                  <body name="ur5e_flange" pos="0 0.0996 0" quat="0.70710678 -0.70710678 0 0">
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
  <!-- Torque motors: 150 N m on joints 1-3, 28 on 4-6 (kp = 3 * range width = 900 / 168). -->
  <actuator>
    <motor name="ur5e_shoulder_pan_motor" joint="ur5e_shoulder_pan" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="ur5e_shoulder_lift_motor" joint="ur5e_shoulder_lift" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="ur5e_elbow_motor" joint="ur5e_elbow" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="ur5e_wrist_1_motor" joint="ur5e_wrist_1" ctrllimited="true" ctrlrange="-28 28"/>
    <motor name="ur5e_wrist_2_motor" joint="ur5e_wrist_2" ctrllimited="true" ctrlrange="-28 28"/>
    <motor name="ur5e_wrist_3_motor" joint="ur5e_wrist_3" ctrllimited="true" ctrlrange="-28 28"/>
  </actuator>
</mujoco>
