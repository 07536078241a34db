<!-- box push scene, planner variant with the planar box (box_push_planar_world.xml). -->
<mujoco model="go1_box_push_planar_planner">
  <include file="planner_options.xml"/>
  <include file="go1.xml"/>
  <include file="box_push_planar_world.xml"/>
</mujoco>
