<!-- rough scene, planner variant. -->
<mujoco model="go1_rough_planner">
  <include file="planner_options.xml"/>
  <include file="go1.xml"/>
  <include file="rough_world.xml"/>
</mujoco>
