<!-- Wipe table (robosuite_v131.md section 6): full size 0.5 x 0.8 x 0.05 m, top centre at
     (0.15, 0, 0.9), low friction (0.03, 0.005, 0.0001), and 100 visual "dirt" markers (radius
     0.02, no collision). Each marker is a mocap body: the Wipe task moves them (mjData.mocap_pos)
     to a new path on every reset and hides wiped ones (alpha 0). The table body's origin is the
     top surface centre. -->
<mujoco>
  <worldbody>
    <body name="wipe_table" pos="0.15 0 0.9">
      <geom name="table_top" class="object" type="box" pos="0 0 -0.025" size="0.25 0.4 0.025"
            friction="0.03 0.005 0.0001" material="table_top"/>
      <geom name="table_leg_1" class="visual" type="cylinder" pos="0.2 0.35 -0.4375" size="0.02 0.4375" material="metal"/>
      <geom name="table_leg_2" class="visual" type="cylinder" pos="-0.2 0.35 -0.4375" size="0.02 0.4375" material="metal"/>
      <geom name="table_leg_3" class="visual" type="cylinder" pos="0.2 -0.35 -0.4375" size="0.02 0.4375" material="metal"/>
      <geom name="table_leg_4" class="visual" type="cylinder" pos="-0.2 -0.35 -0.4375" size="0.02 0.4375" material="metal"/>
    </body>
    <body name="dirt_00" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_00" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_01" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_01" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_02" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_02" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_03" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_03" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_04" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_04" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_05" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_05" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_06" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_06" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_07" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_07" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_08" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_08" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_09" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_09" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_10" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_10" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_11" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_11" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_12" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_12" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_13" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_13" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_14" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_14" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_15" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_15" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_16" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_16" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_17" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_17" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_18" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_18" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_19" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_19" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_20" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_20" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_21" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_21" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_22" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_22" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_23" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_23" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_24" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_24" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_25" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_25" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_26" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_26" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_27" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_27" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_28" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_28" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_29" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_29" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_30" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_30" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_31" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_31" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_32" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_32" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_33" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_33" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_34" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_34" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_35" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_35" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_36" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_36" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_37" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_37" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_38" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_38" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_39" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_39" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_40" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_40" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_41" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_41" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_42" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_42" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_43" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_43" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_44" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_44" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_45" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_45" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_46" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_46" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_47" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_47" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_48" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_48" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_49" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_49" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_50" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_50" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_51" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_51" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_52" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_52" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_53" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_53" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_54" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_54" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_55" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_55" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_56" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_56" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_57" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_57" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_58" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_58" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_59" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_59" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_60" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_60" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_61" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_61" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_62" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_62" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_63" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_63" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_64" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_64" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_65" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_65" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_66" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_66" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_67" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_67" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_68" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_68" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_69" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_69" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_70" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_70" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_71" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_71" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_72" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_72" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_73" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_73" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_74" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_74" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_75" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_75" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_76" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_76" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_77" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_77" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_78" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_78" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_79" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_79" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_80" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_80" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_81" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_81" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_82" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_82" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_83" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_83" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_84" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_84" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_85" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_85" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_86" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_86" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_87" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_87" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_88" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_88" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_89" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_89" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_90" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_90" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_91" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_91" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_92" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_92" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_93" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_93" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_94" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_94" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_95" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_95" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_96" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_96" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_97" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_97" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_98" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_98" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
    <body name="dirt_99" mocap="true" pos="0.15 0 0.9">
      <geom name="dirt_99" class="visual" type="cylinder" size="0.02 0.001" rgba="0.35 0.22 0.10 1"/>
    </body>
  </worldbody>
</mujoco>
