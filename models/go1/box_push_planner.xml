<!-- box push scene, planner variant. -->
<mujoco model="go1_box_push_planner">
  <include file="planner_options.xml"/>
  <include file="go1.xml"/>
  <include file="box_push_world.xml"/>
</mujoco>
