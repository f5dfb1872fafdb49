<!-- Task version 2's model (the task-v2 tag), kept unchanged but for the robot_v2 class so that
     one version-2 difference at a time can be switched on (env.gripper_model / env.door_model: v2;
     src/qavatar_sim/README.md, "Version-2 factors"). -->
<!-- Door task objects, composed the way robosuite composes its Door (tasks_and_robots.md
     section 4; the derivation of every world pose is in src/qavatar_sim/README.md).
       door_table  full size 0.8 x 0.3 x 0.05, top surface centre (-0.2, -0.35, 0.8): it stands
                   to the arm's right (the arm base is at x = -0.56, y = 0).
       door_root   the object's root. The Door task sets its position to the sampled (x, y) and
                   z = 1.1 (the object's bottom, 0.3 below the root, on the table top) and its
                   orientation to the sampled yaw about z, on every reset.
       door_frame  turned by -90 deg about z inside the root (quaternion (0.707388, 0, 0,
                   -0.706825)); two posts (cylinders r 0.05, half-length 0.27) at frame x = 0
                   and x = 0.6.
       door        at frame x = 0.3; hinge about z at door-local x = +0.3 (the x = 0.6 post),
                   0 to 0.35 rad, damping 0.1, no friction (the Door environment's override).
                   Panel box half-sizes (0.2, 0.05, 0.25) with edge cylinders (r 0.05,
                   half-length 0.25) at door-local x = +-0.2. Opening swings the free edge
                   toward door-local -y, the side the handle is on.
       latch       at door-local (-0.15, 0, -0.025), hinge about door-local y (the panel
                   normal), -1.57 to 0.1 rad, return spring stiffness 1 N m/rad, frictionloss
                   0.1, no damping. It carries the handle bar (box half-sizes (0.1, 0.02, 0.02)
                   at latch-local (0.1, -0.15, 0)), the handle site at (0.15, -0.15, 0), and
                   the latch bolt: a capsule (r 0.04, half-length 0.07, along x) at
                   (-0.1, 0.1, 0) that meets the x = 0 post when the door tries to swing and the
                   handle is at rest; turning the handle (negative angles) swings it clear.
     Objects collide with each other (class "object"), except with their parent body, so the
     bolt meets the post (the post's body is the latch's grandparent). -->
<mujoco>
  <worldbody>
    <body name="door_table" pos="-0.2 -0.35 0.8">
      <geom name="door_table_top" class="object" type="box" pos="0 0 -0.025" size="0.4 0.15 0.025"
            material="table_top"/>
      <geom name="door_table_leg_1" class="object" type="cylinder" pos="0.35 0.1 -0.3875" size="0.02 0.3875" material="metal"/>
      <geom name="door_table_leg_2" class="object" type="cylinder" pos="-0.35 0.1 -0.3875" size="0.02 0.3875" material="metal"/>
      <geom name="door_table_leg_3" class="object" type="cylinder" pos="0.35 -0.1 -0.3875" size="0.02 0.3875" material="metal"/>
      <geom name="door_table_leg_4" class="object" type="cylinder" pos="-0.35 -0.1 -0.3875" size="0.02 0.3875" material="metal"/>
    </body>
    <body name="door_root" pos="-0.12 -0.35 1.1" quat="0.70710678 0 0 -0.70710678">
      <site name="door_bottom" pos="0 0 -0.3" size="0.005" rgba="0 0 0 0" group="3"/>
      <body name="door_frame" quat="0.707388 0 0 -0.706825">
        <geom name="door_post_latch" class="object" type="cylinder" pos="0 0 0" size="0.05 0.27" material="wood_dark"/>
        <geom name="door_post_hinge" class="object" type="cylinder" pos="0.6 0 0" size="0.05 0.27" material="wood_dark"/>
        <body name="door" pos="0.3 0 0">
          <inertial pos="0.0296816 -0.00152345 0" quat="0.701072 0 0 0.713091" mass="2.43455"
                    diaginertia="0.0913751 0.0521615 0.043714"/>
          <joint name="door_hinge" type="hinge" pos="0.3 0 0" axis="0 0 1" limited="true" range="0 0.35"
                 damping="0.1" frictionloss="0"/>
          <geom name="door_panel" class="object" type="box" size="0.2 0.05 0.25" material="wood"/>
          <geom name="door_edge_hinge" class="object" type="cylinder" pos="0.2 0 0" size="0.05 0.25" material="wood"/>
          <geom name="door_edge_latch" class="object" type="cylinder" pos="-0.2 0 0" size="0.05 0.25" material="wood"/>
          <body name="latch" pos="-0.15 0 -0.025">
            <inertial pos="-0.017762 0.0138544 0" quat="0.365653 0.605347 -0.36522 0.605365" mass="0.1"
                      diaginertia="0.0483771 0.0410001 0.0111013"/>
            <joint name="latch" type="hinge" axis="0 1 0" limited="true" range="-1.57 0.1" stiffness="1"
                   springref="0" frictionloss="0.1" damping="0"/>
            <geom name="handle_spindle" class="object" type="cylinder" fromto="0 -0.15 0 0 0.15 0" size="0.05" material="metal"/>
            <geom name="handle_bar" class="object" type="box" pos="0.1 -0.15 0" size="0.1 0.02 0.02" material="metal"/>
            <geom name="latch_bolt" class="object" type="capsule" fromto="-0.17 0.1 0 -0.03 0.1 0" size="0.04" material="metal"/>
            <site name="handle" pos="0.15 -0.15 0" size="0.01" rgba="0.2 0.9 0.2 0.6" group="2"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
