<!-- ball dribble scene, planner variant. -->
<mujoco model="go1_ball_planner">
  <include file="planner_options.xml"/>
  <include file="go1.xml"/>
  <include file="ball_world.xml"/>
</mujoco>
