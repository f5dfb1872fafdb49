<!-- Shared by every qavatar scene: compiler, physics options, memory, materials.
     Physics options as robosuite v1.3.1's base.xml (robosuite_v131.md section 1): 0.002 s Euler,
     elliptic friction cones with impratio 20, air density 1.2 and viscosity 2e-5 (MuJoCo's
     inertia-box drag; tiny).
     Collision bits used by all models (MuJoCo collides two geoms when
     (contype1 & conaffinity2) || (contype2 & conaffinity1)):
       objects (floor, table, door, mount): contype 1, conaffinity 1
       robot links, gripper, tool:          contype 2, conaffinity 3
     so the robot collides with objects and with itself, as robosuite's arms do (MuJoCo
     filters parent-child pairs; the few pairs our primitives make touch at rest are excluded
     in the arm files, see the sim README); visual-only geoms use contype 0, conaffinity 0. -->
<mujoco>
  <compiler angle="radian" inertiafromgeom="false" coordinate="local"/>
  <!-- 0.002 s physics step; 25 steps per 20 Hz control period -->
  <!-- ${cone}, ${impratio}, ${density}, ${viscosity} and ${robot_conaffinity} are robosuite's
       (elliptic, 20, 1.2, 2e-5, 3) unless the task's contact_model is v2 (task version 2's
       pyramidal cone, impratio 1, no air, no self-collision: src/tasks/sim_env.cpp). -->
  <option timestep="0.002" integrator="Euler" cone="${cone}" impratio="${impratio}" density="${density}"
          viscosity="${viscosity}" gravity="0 0 -9.81"/>
  <!-- contact/constraint capacity: the scenes have tens of contacts; larger sizes cost
       load time (MuJoCo 2.2 preallocates its stack from these) -->
  <size njmax="1500" nconmax="400"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.82 0.82 0.80" rgb2="0.70 0.70 0.68"
             width="256" height="256"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.9 0.92 0.95" rgb2="0.6 0.65 0.7"
             width="256" height="256"/>
    <material name="floor" texture="floor_tex" texrepeat="6 6" reflectance="0.05"/>
    <material name="panda_white" rgba="0.93 0.93 0.93 1"/>
    <material name="panda_dark" rgba="0.25 0.25 0.27 1"/>
    <material name="ur_blue" rgba="0.45 0.65 0.85 1"/>
    <material name="ur_grey" rgba="0.75 0.77 0.80 1"/>
    <material name="metal" rgba="0.55 0.55 0.58 1" specular="0.6"/>
    <material name="rubber" rgba="0.12 0.12 0.12 1"/>
    <material name="wood" rgba="0.62 0.45 0.30 1"/>
    <material name="wood_dark" rgba="0.40 0.28 0.18 1"/>
    <material name="table_top" rgba="0.86 0.84 0.78 1"/>
    <material name="pad" rgba="0.15 0.45 0.25 1"/>
    <material name="dirt" rgba="0.35 0.22 0.10 1"/>
    <material name="pedestal" rgba="0.30 0.30 0.32 1"/>
  </asset>
  <default>
    <default class="object">
      <geom contype="1" conaffinity="1" condim="3" friction="1 0.005 0.0001"/>
    </default>
    <default class="robot">
      <geom contype="2" conaffinity="${robot_conaffinity}" condim="3" friction="1 0.005 0.0001"/>
      <joint limited="true"/>
    </default>
    <!-- the version-2 grippers (models/v2/): their links touch objects and the arm, not each
         other (version 2 had no self-collision; their primitives overlap inside the linkage) -->
    <default class="robot_v2">
      <geom contype="2" conaffinity="1" condim="3" friction="1 0.005 0.0001"/>
      <joint limited="true"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>
  <worldbody>
    <light name="key" pos="0.5 -1.0 3.0" dir="-0.2 0.3 -1" directional="false" diffuse="0.6 0.6 0.6"
           castshadow="true"/>
    <geom name="floor" class="object" type="plane" size="3 3 0.05" material="floor"/>
  </worldbody>
</mujoco>
