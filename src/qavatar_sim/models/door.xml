<!-- Door task objects as robosuite v1.3.1 composes door_lock.xml (robosuite_v131.md section 5;
     sizes are half-sizes, positions in the parent frame; the world poses are derived in the
     sim README and read back by test_door).
       door_table  box 0.8 x 0.3 x 0.05 (full), top centre (-0.2, -0.35, 0.8); legs visual only.
       door_root   the object's root. The Door task writes its position (the sampled x, y and
                   z 1.1) and its yaw about z at every reset.
       door_frame  at root (0, 0.22, 0), turned -89.954 deg about z (quaternion (0.707388, 0, 0,
                   -0.706825)); two posts, cylinders r 0.03, half-length 0.3: hinge side at
                   frame x 0.555, latch side at frame x 0.045.
       door        at frame x 0.3; hinge about z at door-local x 0.255 (on the hinge post's axis),
                   0 to 0.4 rad, damping 0.1, no friction (the Door environment's override).
                   One panel box (0.22, 0.02, 0.29), friction (1, 1, 1).
       latch       at door-local (-0.175, 0, -0.025), hinge about door-local y (the panel
                   normal), -1.57 to 1.57 rad, return spring 1 N m/rad about 0, frictionloss 0.1,
                   no damping. It carries the handle base (cylinder r 0.025 along y, from y
                   +0.0625 to -0.125), the lever (box (0.075, 0.015, 0.02) at (0.075, -0.10, 0)),
                   the bolt (box (0.025, 0.0125, 0.03125) turned 90 deg about y at (-0.03125,
                   0.05, 0)) and its tip (cylinder r 0.025, half-length 0.0125, axis y, at
                   (-0.0625, 0.05, 0)), and the handle site at (0.125, -0.10, 0), 0.025 inboard
                   of the lever's free end. With the handle at rest the tip meets the latch-side
                   post after a few mm of swing; turned about 1.23 rad either way it clears it.
     The frame is welded to the world, so the door and latch collide with the posts; latch and
     door (parent and child) do not collide. Defaults everywhere else (class "object"). -->
<mujoco>
  <worldbody>
    <body name="door_table" pos="-0.2 -0.35 0.8">
      <geom name="door_table_top" class="object" type="box" pos="0 0 -0.025" size="0.4 0.15 0.025"
            material="table_top"/>
      <geom name="door_table_leg_1" class="visual" type="cylinder" pos="0.35 0.1 -0.3875" size="0.02 0.3875" material="metal"/>
      <geom name="door_table_leg_2" class="visual" type="cylinder" pos="-0.35 0.1 -0.3875" size="0.02 0.3875" material="metal"/>
      <geom name="door_table_leg_3" class="visual" type="cylinder" pos="0.35 -0.1 -0.3875" size="0.02 0.3875" material="metal"/>
      <geom name="door_table_leg_4" class="visual" type="cylinder" pos="-0.35 -0.1 -0.3875" size="0.02 0.3875" material="metal"/>
    </body>
    <body name="door_root" pos="-0.12 -0.35 1.1" quat="0.70710678 0 0 -0.70710678">
      <site name="door_bottom" pos="0 0 -0.3" size="0.005" rgba="0 0 0 0" group="3"/>
      <body name="door_frame" pos="0 0.22 0" quat="0.707388 0 0 -0.706825">
        <geom name="door_post_hinge" class="object" type="cylinder" pos="0.555 0 0" size="0.03 0.3" material="wood_dark"/>
        <geom name="door_post_latch" class="object" type="cylinder" pos="0.045 0 0" size="0.03 0.3" material="wood_dark"/>
        <body name="door" pos="0.3 0 0">
          <inertial pos="0.0296816 -0.00152345 0" quat="0.701072 0 0 0.713091" mass="2.43455"
                    diaginertia="0.0913751 0.0521615 0.043714"/>
          <joint name="door_hinge" type="hinge" pos="0.255 0 0" axis="0 0 1" limited="true" range="0 0.4"
                 damping="0.1" frictionloss="0"/>
          <geom name="door_panel" class="object" type="box" size="0.22 0.02 0.29" friction="1 1 1" material="wood"/>
          <body name="latch" pos="-0.175 0 -0.025">
            <inertial pos="-0.017762 0.0138544 0" quat="0.365653 0.605347 -0.36522 0.605365" mass="0.1"
                      diaginertia="0.0483771 0.0410001 0.0111013"/>
            <joint name="latch" type="hinge" axis="0 1 0" limited="true" range="-1.57 1.57" stiffness="1"
                   springref="0" frictionloss="0.1" damping="0"/>
            <geom name="handle_base" class="object" type="cylinder" fromto="0 0.0625 0 0 -0.125 0" size="0.025" material="metal"/>
            <geom name="handle_bar" class="object" type="box" pos="0.075 -0.10 0" size="0.075 0.015 0.02" material="metal"/>
            <geom name="latch_bolt" class="object" type="box" pos="-0.03125 0.05 0" quat="0.70710678 0 0.70710678 0"
                  size="0.025 0.0125 0.03125" material="metal"/>
            <geom name="latch_tip" class="object" type="cylinder" pos="-0.0625 0.05 0" quat="0.70710678 0.70710678 0 0"
                  size="0.025 0.0125" material="metal"/>
            <site name="handle" pos="0.125 -0.10 0" size="0.02" rgba="0.2 0.9 0.2 0.6" group="2"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
