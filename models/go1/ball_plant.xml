<!-- ball dribble scene, plant variant. -->
<mujoco model="go1_ball_plant">
  <include file="plant_options.xml"/>
  <include file="go1.xml"/>
  <include file="ball_world.xml"/>
</mujoco>
