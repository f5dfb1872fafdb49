<!-- Franka Emika Panda as robosuite v1.3.1 builds it (robosuite_v131.md section 4): the body
     frames of its robot XML (every joint axis the body's local z), robosuite's simplified
     inertials (isotropic diagonals, not the published Franka values), damping 0.1 (joints 1-5)
     / 0.01 (6-7), frictionloss 0.1, armature 5/(i+1), torque motors +-80 / +-12 N m.
     panda_hand is robosuite's right_hand (0.1065 along link7 z, turned -45 deg about z), where
     ${eef_bodies} (gripper or tool) is mounted. Collision geometry is primitive (capsules
     between joint origins; robosuite's meshes are not ours); the arm collides with itself
     except the pairs excluded below. Variables: ${base_pos}, ${eef_bodies}. -->
<mujoco>
  <worldbody>
    <body name="panda_link0" pos="${base_pos}" childclass="robot">
      <inertial pos="0 0 0.05" mass="4" diaginertia="0.4 0.4 0.4"/>
      <geom name="panda_link0_geom" type="cylinder" pos="0 0 0.07" size="0.08 0.07" material="panda_white"/>
      <body name="panda_link1" pos="0 0 0.333">
        <inertial pos="0 0 -0.07" mass="3" diaginertia="0.3 0.3 0.3"/>
        <joint name="panda_joint1" type="hinge" axis="0 0 1" range="-2.8973 2.8973"
               damping="0.1" frictionloss="0.1" armature="5.0"/>
        <geom name="panda_link1_geom" type="capsule" fromto="0 0 -0.17 0 0 -0.02" size="0.065" material="panda_white"/>
        <body name="panda_link2" quat="0.70710678 -0.70710678 0 0">
          <inertial pos="0 -0.1 0" mass="3" diaginertia="0.3 0.3 0.3"/>
          <joint name="panda_joint2" type="hinge" axis="0 0 1" range="-1.7628 1.7628"
                 damping="0.1" frictionloss="0.1" armature="2.5"/>
          <geom name="panda_link2_geom" type="capsule" fromto="0 0 -0.06 0 0 0.06" size="0.065" material="panda_white"/>
          <geom name="panda_link2_arm" type="capsule" fromto="0 -0.02 0 0 -0.22 0" size="0.06" material="panda_white"/>
          <body name="panda_link3" pos="0 -0.316 0" quat="0.70710678 0.70710678 0 0">
            <inertial pos="0.04 0 -0.05" mass="2" diaginertia="0.2 0.2 0.2"/>
            <joint name="panda_joint3" type="hinge" axis="0 0 1" range="-2.8973 2.8973"
                   damping="0.1" frictionloss="0.1" armature="1.6666667"/>
            <geom name="panda_link3_geom" type="capsule" fromto="0 0 -0.10 0 0 -0.01" size="0.06" material="panda_white"/>
            <geom name="panda_link3_elbow" type="capsule" fromto="0.01 0 0 0.0825 0 0" size="0.055" material="panda_white"/>
            <body name="panda_link4" pos="0.0825 0 0" quat="0.70710678 0.70710678 0 0">
              <inertial pos="-0.04 0.05 0" mass="2" diaginertia="0.2 0.2 0.2"/>
              <joint name="panda_joint4" type="hinge" axis="0 0 1" range="-3.0718 -0.0698"
                     damping="0.1" frictionloss="0.1" armature="1.25"/>
              <geom name="panda_link4_geom" type="capsule" fromto="0 0 -0.05 0 0 0.05" size="0.06" material="panda_white"/>
              <geom name="panda_link4_arm" type="capsule" fromto="-0.0825 0.09 0 -0.0825 0.30 0" size="0.055" material="panda_white"/>
              <geom name="panda_link4_knee" type="capsule" fromto="-0.01 0.03 0 -0.0825 0.09 0" size="0.055" material="panda_white"/>
              <body name="panda_link5" pos="-0.0825 0.384 0" quat="0.70710678 -0.70710678 0 0">
                <inertial pos="0 0 -0.15" mass="2" diaginertia="0.2 0.2 0.2"/>
                <joint name="panda_joint5" type="hinge" axis="0 0 1" range="-2.8973 2.8973"
                       damping="0.1" frictionloss="0.1" armature="1.0"/>
                <geom name="panda_link5_geom" type="capsule" fromto="0 0 -0.05 0 0 0.0" size="0.06" material="panda_white"/>
                <body name="panda_link6" quat="0.70710678 0.70710678 0 0">
                  <inertial pos="0.06 0 0" mass="1.5" diaginertia="0.1 0.1 0.1"/>
                  <joint name="panda_joint6" type="hinge" axis="0 0 1" range="-0.0175 3.7525"
                         damping="0.01" frictionloss="0.1" armature="0.8333333"/>
                  <geom name="panda_link6_geom" type="capsule" fromto="0 0 -0.04 0 0 0.02" size="0.055" material="panda_white"/>
                  <geom name="panda_link6_arm" type="capsule" fromto="0.02 0 0 0.088 0 0" size="0.05" material="panda_dark"/>
                  <body name="panda_link7" pos="0.088 0 0" quat="0.70710678 0.70710678 0 0">
                    <inertial pos="0 0 0.08" mass="0.5" diaginertia="0.05 0.05 0.05"/>
                    <joint name="panda_joint7" type="hinge" axis="0 0 1" range="-2.8973 2.8973"
                           damping="0.01" frictionloss="0.1" armature="0.7142857"/>
                    <geom name="panda_link7_geom" type="cylinder" pos="0 0 0.06" size="0.045 0.035" material="panda_white"/>
                    <!-- right_hand at 0.1065 along link7 z, turned -45 deg about z -->
                    <body name="panda_hand" pos="0 0 0.1065" quat="0.92387953 0 0 -0.38268343">
                      <inertial pos="0 0 0" mass="0.5" diaginertia="0.05 0.05 0.05"/>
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
  <contact>
    <!-- link0 is welded to the world, so MuJoCo's parent-child filter does not cover it: our
         link0 cylinder and link1 capsule overlap at the joint at every angle -->
    <exclude body1="panda_link0" body2="panda_link1"/>
    <!-- at the rest pose (elbow folded to -2.62 rad, joint 6 at 2.94) our link capsules, which
         are fatter than robosuite's meshes near the joints, touch their second neighbours -->
    <exclude body1="panda_link4" body2="panda_link6"/>
    <exclude body1="panda_link5" body2="panda_link7"/>
  </contact>
  <!-- Torque motors, ranges as robosuite (80 N m on joints 1-5, 12 on 6-7); the joint-velocity
       controller computes the torques. -->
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
