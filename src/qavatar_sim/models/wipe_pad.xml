<!-- robosuite v1.3.1's WipingGripper (robosuite_v131.md section 6), mounted in the hand/flange
     frame: the tool body at 0.015 from the hand, turned -90 deg about z, 0.03 kg. In the tool
     frame: 14 boxes (half 0.005 x 0.01 x 0.015) in two rows at y +-0.02, 7 cross bars (half
     0.005 x 0.03 x 0.005) recessed 1 cm from the face, and 14 spheres (r 0.001) on the face
     plane z = +0.015 at y +-0.025, the four outer ones the corners of the wipe test. Contact
     parameters as robosuite: boxes solref 0.05 1 / solimp 0.2 0.9 0.01, bars solimp 0.001 0.3
     0.01, spheres solref 1 2 / solimp 0 0.1 0.01, all solmix 10000 and friction 0.001 (so the
     table's 0.03 applies to the wiping contact: MuJoCo takes the larger). "ft_site" (robosuite's
     ft_frame, the force/torque sensor of wipe_pad_sensors.xml) is the tool body's origin, the
     pad's volume centre; "wipe_site" (the eef_pos, robosuite's grip_site of this tool) the
     centre of the contact face, 0.03 from the hand. -->
<mujoco>
  <body name="wipe_tool" pos="0 0 0.015" quat="0.70710678 0 0 -0.70710678" childclass="robot">
    <inertial pos="0 0 0" mass="0.03" diaginertia="0.01 0.01 0.01"/>
    <site name="ft_site" pos="0 0 0" size="0.01" rgba="0 0 1 0.3" group="3"/>
    <site name="wipe_site" pos="0 0 0.015" size="0.006" rgba="1 0.2 0.2 0.6" group="2"/>
    <geom name="wipe_pad_visual" class="visual" type="box" size="0.06 0.025 0.015" material="pad"/>
    <geom name="wipe_box_a0" type="box" pos="0.055 0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_a1" type="box" pos="0.04 0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_a2" type="box" pos="0.02 0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_a3" type="box" pos="0 0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_a4" type="box" pos="-0.02 0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_a5" type="box" pos="-0.04 0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_a6" type="box" pos="-0.055 0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_b0" type="box" pos="0.055 -0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_b1" type="box" pos="0.04 -0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_b2" type="box" pos="0.02 -0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_b3" type="box" pos="0 -0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_b4" type="box" pos="-0.02 -0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_b5" type="box" pos="-0.04 -0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_box_b6" type="box" pos="-0.055 -0.02 0" size="0.005 0.01 0.015" solimp="0.2 0.9 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_corner1" type="sphere" pos="0.06 0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_a1" type="sphere" pos="0.04 0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_a2" type="sphere" pos="0.02 0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_a3" type="sphere" pos="0 0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_a4" type="sphere" pos="-0.02 0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_a5" type="sphere" pos="-0.04 0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_corner2" type="sphere" pos="-0.06 0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_corner3" type="sphere" pos="0.06 -0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_b1" type="sphere" pos="0.04 -0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_b2" type="sphere" pos="0.02 -0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_b3" type="sphere" pos="0 -0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_b4" type="sphere" pos="-0.02 -0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_sphere_b5" type="sphere" pos="-0.04 -0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_corner4" type="sphere" pos="-0.06 -0.025 0.015" size="0.001" solimp="0 0.1 0.01" solmix="10000" solref="1 2" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_bar_0" type="box" pos="0.055 0 0" size="0.005 0.03 0.005" solimp="0.001 0.3 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_bar_1" type="box" pos="0.04 0 0" size="0.005 0.03 0.005" solimp="0.001 0.3 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_bar_2" type="box" pos="0.02 0 0" size="0.005 0.03 0.005" solimp="0.001 0.3 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_bar_3" type="box" pos="0 0 0" size="0.005 0.03 0.005" solimp="0.001 0.3 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_bar_4" type="box" pos="-0.02 0 0" size="0.005 0.03 0.005" solimp="0.001 0.3 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_bar_5" type="box" pos="-0.04 0 0" size="0.005 0.03 0.005" solimp="0.001 0.3 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
    <geom name="wipe_bar_6" type="box" pos="-0.055 0 0" size="0.005 0.03 0.005" solimp="0.001 0.3 0.01" solmix="10000" solref="0.05 1" friction="0.001 0.005 0.0001" material="pad"/>
  </body>
</mujoco>
