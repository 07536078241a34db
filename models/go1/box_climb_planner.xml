<!-- box climb scene, planner variant. -->
<mujoco model="go1_box_climb_planner">
  <include file="planner_options.xml"/>
  <include file="go1.xml"/>
  <include file="box_climb_world.xml"/>
</mujoco>
