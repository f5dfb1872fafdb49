<!-- Door scene: shared settings, the arm on its pedestal with its end effector, and the door
     objects. The scene builder (src/scene.cpp) fills ${robot}, ${arm_file}, ${eef_bodies},
     ${eef_extras}, ${door_file} (door.xml, or v2/door.xml for the ablation)
     and the mount and contact variables, then expands the includes. -->
<mujoco model="door_${robot}">
  <include file="common.xml"/>
  <include file="mount.xml"/>
  <include file="${arm_file}"/>
  <include file="${eef_extras}"/>
  <include file="${door_file}"/>
</mujoco>
