<!-- Wipe scene: shared settings, the arm on its pedestal with its end effector, and the wipe
     objects. The scene builder (src/scene.cpp) fills ${robot}, ${arm_file}, ${eef_bodies},
     ${eef_extras} and the mount variables, then expands the includes. -->
<mujoco model="wipe_${robot}">
  <include file="common.xml"/>
  <include file="mount.xml"/>
  <include file="${arm_file}"/>
  <include file="${eef_extras}"/>
  <include file="wipe.xml"/>
</mujoco>
