<!-- Wiping tool (bodies, mounted in the hand/flange frame, z out of the flange): a short mount
     and a flat pad 0.12 x 0.05 x 0.03 m (full size). "ft_site" at the mount carries the
     force/torque sensor (wipe_pad_sensors.xml); "wipe_site" is the centre of the pad (the Wipe
     task's eef_pos); the pad's contact face is its far face (z = 0.09), normal = flange z.
     The pad's friction is below the table's so that MuJoCo (which takes the larger of the two
     geoms') applies the reference table friction (0.03, 0.005, 0.0001) to the wiping contact. -->
<mujoco>
  <body name="wipe_tool" pos="0 0 0" childclass="robot">
    <inertial pos="0 0 0.05" mass="0.25" diaginertia="2.0e-4 2.0e-4 1.0e-4"/>
    <site name="ft_site" pos="0 0 0" size="0.01" rgba="0 0 1 0.3" group="3"/>
    <geom name="wipe_mount_geom" type="cylinder" pos="0 0 0.03" size="0.02 0.03" material="metal"/>
    <geom name="wipe_pad_geom" type="box" pos="0 0 0.075" size="0.06 0.025 0.015" material="pad"
          friction="0.001 0.005 0.0001"/>
    <site name="wipe_site" pos="0 0 0.075" size="0.006" rgba="1 0.2 0.2 0.6" group="2"/>
  </body>
</mujoco>
