<!-- An arm alone on its pedestal (controller and kinematics tests, model inspection). -->
<mujoco model="arm_${robot}">
  <include file="common.xml"/>
  <include file="${arm_file}"/>
  <include file="${eef_extras}"/>
</mujoco>
