<!-- Force/torque at the wiping tool's mount (N, N m, in ft_site's frame). -->
<mujoco>
  <sensor>
    <force name="tool_force" site="ft_site"/>
    <torque name="tool_torque" site="ft_site"/>
  </sensor>
</mujoco>
