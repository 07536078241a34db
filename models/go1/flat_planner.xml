<!-- flat scene, planner variant. -->
<mujoco model="go1_flat_planner">
  <include file="planner_options.xml"/>
  <include file="go1.xml"/>
  <include file="flat_world.xml"/>
</mujoco>
