<!-- Latched door in its frame (tasks_and_robots.md section 4). The static body "door_frame" is
     placed per reset (x, y, yaw) by the Door task (its origin is the placement point). The
     door itself is offset inside it (body "door_assembly", origin = centre of the closed panel)
     so that at the nominal placement the handle is in front of the arm (handle site about
     (-0.055, -0.05, 0.93) in the world). Local axes of door_assembly: x along the panel (hinge
     at +x), y the panel normal (the robot side is -y), z up. The frame stands on a stand whose
     top is at z = 0.8 (the reference table height); the stand lies behind the handle's
     sweep so the lever can turn its full range.
       door   hinge joint about z at the panel's +x edge, 0 to 0.4 rad, damping 0.1, no friction;
              opening swings the free edge toward -y (toward the robot).
       latch  lever handle on a hinge about the panel normal (y), +-1.57 rad, weak return spring
              (stiffness 1 N m/rad, frictionloss 0.1). A bolt on the handle's axis reaches past the
              panel's free edge behind a keeper on the frame post: with the handle at rest the bolt
              hits the keeper and the door cannot swing; turning the handle past ~0.36 rad (either
              way) lifts the bolt clear of the keeper.
     The handle site "handle" is at the bar's free end. -->
<mujoco>
  <worldbody>
    <body name="door_frame" pos="-0.12 -0.35 1.13" quat="0.70710678 0 0 -0.70710678">
      <body name="door_assembly" pos="-0.30 0.135 0">
      <geom name="door_stand" class="object" type="box" pos="0 0.055 -0.73" size="0.32 0.085 0.4" material="wood_dark"/>
      <geom name="door_post_hinge" class="object" type="box" pos="0.25 0.01 0" size="0.02 0.03 0.33" material="wood_dark"/>
      <geom name="door_post_latch" class="object" type="box" pos="-0.29 0.01 0" size="0.02 0.03 0.33" material="wood_dark"/>
      <geom name="door_top" class="object" type="box" pos="-0.02 0.01 0.35" size="0.29 0.03 0.02" material="wood_dark"/>
      <geom name="door_bottom" class="object" type="box" pos="-0.02 0.01 -0.315" size="0.29 0.03 0.015" material="wood_dark"/>
      <geom name="door_keeper" class="object" type="box" pos="-0.25 -0.021 -0.20" size="0.02 0.0095 0.02" material="metal"/>
      <!-- The door body's origin is the panel centre (as in robosuite), so door_pos moves as
           the door swings; the hinge axis is at the panel's +x edge. -->
      <body name="door" pos="0 0 0">
        <inertial pos="0 0 0" mass="2.0" diaginertia="0.0563 0.0883 0.0325"/>
        <joint name="door_hinge" type="hinge" pos="0.22 0 0" axis="0 0 1" limited="true" range="0 0.4"
               damping="0.1" frictionloss="0"/>
        <geom name="door_panel" class="object" type="box" pos="0 0 0" size="0.22 0.02 0.29" material="wood"/>
        <body name="latch" pos="-0.15 -0.02 -0.20">
          <inertial pos="0.005 -0.03 0" mass="0.1" diaginertia="2e-4 3e-4 2e-4"/>
          <joint name="latch" type="hinge" axis="0 1 0" limited="true" range="-1.57 1.57" stiffness="1"
                 springref="0" frictionloss="0.1" damping="0.01" armature="0.001"/>
          <geom name="handle_spindle" class="object" type="cylinder" fromto="0 0 0 0 -0.05 0" size="0.012" material="metal"/>
          <geom name="handle_bar" class="object" type="box" pos="0.075 -0.05 0" size="0.075 0.015 0.02" material="metal"/>
          <geom name="latch_bolt" class="object" type="box" pos="-0.055 0.02 0" size="0.055 0.008 0.008" material="metal"/>
          <site name="handle" pos="0.15 -0.05 0" size="0.01" rgba="0.2 0.9 0.2 0.6" group="2"/>
        </body>
      </body>
      </body>
    </body>
  </worldbody>
</mujoco>
