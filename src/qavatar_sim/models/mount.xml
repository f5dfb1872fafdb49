<!-- robosuite's RethinkMount under the arm (robosuite_v131.md section 4): three world-welded
     collision geoms placed relative to the arm's base origin ${base_pos} (z 0.912). The feet's
     bottom is at z 0.009, the pedestal's top 0.03 above the base plane. Class "object": the arm
     collides with it (Wipe counts such a contact as an arm contact). -->
<mujoco>
  <worldbody>
    <body name="mount" pos="${base_pos}">
      <geom name="mount_controller_box" class="object" type="box" pos="-0.325 0 -0.37"
            size="0.11 0.2 0.265" material="pedestal"/>
      <geom name="mount_feet" class="object" type="box" pos="-0.1225 0 -0.748"
            size="0.385 0.35 0.155" material="pedestal"/>
      <geom name="mount_pedestal" class="object" type="cylinder" pos="-0.02 0 -0.28"
            size="0.18 0.31" material="pedestal"/>
    </body>
  </worldbody>
</mujoco>
