<!-- Franka Emika Panda, 7 revolute joints (every axis is the body's local z), written from the
     published body frames (tasks_and_robots.md section 6): each body's pos/quat is the frame of
     the Craig (modified) DH table, so FK matches the DH chain exactly. Masses, centres of mass
     and diagonal inertias are the published values. Geometry is primitive (capsules between
     joint origins), collision class "robot". Joint damping/friction/armature as robosuite:
     damping 0.1 (joints 1-5) / 0.01 (6-7), frictionloss 0.1, armature 5/(i+1).
     Variables filled by the scene builder: ${base_pos} (link0 origin, world), ${pedestal_pos},
     ${pedestal_size} (cylinder radius and half height), ${eef_bodies} (gripper or tool file,
     mounted on panda_hand). -->
<mujoco>
  <worldbody>
    <geom name="pedestal" class="object" type="cylinder" pos="${pedestal_pos}" size="${pedestal_size}"
          material="pedestal"/>
    <body name="panda_link0" pos="${base_pos}" childclass="robot">
      <inertial pos="-0.041 -0.0001 0.050" mass="0.6298" diaginertia="0.00315 0.00388 0.00429"/>
      <geom name="panda_link0_geom" type="cylinder" pos="0 0 0.07" size="0.08 0.07" material="panda_white"/>
      <body name="panda_link1" pos="0 0 0.333">
        <inertial pos="0.0039 0.0021 -0.0476" mass="4.9707" diaginertia="0.70337 0.70661 0.00912"/>
        <joint name="panda_joint1" type="hinge" axis="0 0 1" range="-2.8973 2.8973"
               damping="0.1" frictionloss="0.1" armature="5.0"/>
        <geom name="panda_link1_geom" type="capsule" fromto="0 0 -0.17 0 0 -0.02" size="0.065" material="panda_white"/>
        <body name="panda_link2" quat="0.70710678 -0.70710678 0 0">
          <inertial pos="-0.0031 -0.0287 0.0035" mass="0.6469" diaginertia="0.00796 0.02811 0.02600"/>
          <joint name="panda_joint2" type="hinge" axis="0 0 1" range="-1.7628 1.7628"
                 damping="0.1" frictionloss="0.1" armature="2.5"/>
          <geom name="panda_link2_geom" type="capsule" fromto="0 0 -0.06 0 0 0.06" size="0.065" material="panda_white"/>
          <geom name="panda_link2_arm" type="capsule" fromto="0 -0.02 0 0 -0.22 0" size="0.06" material="panda_white"/>
          <body name="panda_link3" pos="0 -0.316 0" quat="0.70710678 0.70710678 0 0">
            <inertial pos="0.0275 0.0393 -0.0665" mass="3.2286" diaginertia="0.03724 0.03616 0.01083"/>
            <joint name="panda_joint3" type="hinge" axis="0 0 1" range="-2.8973 2.8973"
                   damping="0.1" frictionloss="0.1" armature="1.6666667"/>
            <geom name="panda_link3_geom" type="capsule" fromto="0 0 -0.10 0 0 -0.01" size="0.06" material="panda_white"/>
            <geom name="panda_link3_elbow" type="capsule" fromto="0.01 0 0 0.0825 0 0" size="0.055" material="panda_white"/>
            <body name="panda_link4" pos="0.0825 0 0" quat="0.70710678 0.70710678 0 0">
              <inertial pos="-0.0532 0.1044 0.0275" mass="3.5879" diaginertia="0.02585 0.01955 0.02832"/>
              <joint name="panda_joint4" type="hinge" axis="0 0 1" range="-3.0718 -0.0698"
                     damping="0.1" frictionloss="0.1" armature="1.25"/>
              <geom name="panda_link4_geom" type="capsule" fromto="0 0 -0.05 0 0 0.05" size="0.06" material="panda_white"/>
              <geom name="panda_link4_arm" type="capsule" fromto="-0.0825 0.09 0 -0.0825 0.30 0" size="0.055" material="panda_white"/>
              <geom name="panda_link4_knee" type="capsule" fromto="-0.01 0.03 0 -0.0825 0.09 0" size="0.055" material="panda_white"/>
              <body name="panda_link5" pos="-0.0825 0.384 0" quat="0.70710678 -0.70710678 0 0">
                <inertial pos="-0.0120 0.0411 -0.0384" mass="1.2259" diaginertia="0.03555 0.02947 0.00863"/>
                <joint name="panda_joint5" type="hinge" axis="0 0 1" range="-2.8973 2.8973"
                       damping="0.1" frictionloss="0.1" armature="1.0"/>
                <geom name="panda_link5_geom" type="capsule" fromto="0 0 -0.05 0 0 0.0" size="0.06" material="panda_white"/>
                <body name="panda_link6" quat="0.70710678 0.70710678 0 0">
                  <inertial pos="0.0601 -0.0141 -0.0105" mass="1.6666" diaginertia="0.00196 0.00435 0.00543"/>
                  <joint name="panda_joint6" type="hinge" axis="0 0 1" range="-0.0175 3.7525"
                         damping="0.01" frictionloss="0.1" armature="0.8333333"/>
                  <geom name="panda_link6_geom" type="capsule" fromto="0 0 -0.04 0 0 0.02" size="0.055" material="panda_white"/>
                  <geom name="panda_link6_arm" type="capsule" fromto="0.02 0 0 0.088 0 0" size="0.05" material="panda_dark"/>
                  <body name="panda_link7" pos="0.088 0 0" quat="0.70710678 0.70710678 0 0">
                    <inertial pos="0.0105 -0.0043 0.0616" mass="0.7355" diaginertia="0.01252 0.01003 0.00482"/>
                    <joint name="panda_joint7" type="hinge" axis="0 0 1" range="-2.8973 2.8973"
                           damping="0.01" frictionloss="0.1" armature="0.7142857"/>
                    <geom name="panda_link7_geom" type="cylinder" pos="0 0 0.06" size="0.045 0.035" material="panda_white"/>
                    <!-- flange at d = 0.107 along link7 z, hand turned -45 deg about z -->
                    <body name="panda_hand" pos="0 0 0.107" quat="0.92387953 0 0 -0.38268343">
                      <inertial pos="-0.01 0 0.03" mass="0.73" diaginertia="0.001 0.0025 0.0017"/>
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
    </body>
  </worldbody>
  <!-- Torque motors, ranges as robosuite (80 N m on joints 1-5, 12 on 6-7); the joint-velocity
       controller computes the torques (kp = 3 * range width). -->
  <actuator>
    <motor name="panda_joint1_motor" joint="panda_joint1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="panda_joint2_motor" joint="panda_joint2" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="panda_joint3_motor" joint="panda_joint3" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="panda_joint4_motor" joint="panda_joint4" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="panda_joint5_motor" joint="panda_joint5" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="panda_joint6_motor" joint="panda_joint6" ctrllimited="true" ctrlrange="-12 12"/>
    <motor name="panda_joint7_motor" joint="panda_joint7" ctrllimited="true" ctrlrange="-12 12"/>
  </actuator>
</mujoco>
