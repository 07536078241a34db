<!-- stairs scene, planner variant. -->
<mujoco model="go1_stairs_planner">
  <include file="planner_options.xml"/>
  <include file="go1.xml"/>
  <include file="stairs_world.xml"/>
</mujoco>
