<!-- box climb scene, plant variant. -->
<mujoco model="go1_box_climb_plant">
  <include file="plant_options.xml"/>
  <include file="go1.xml"/>
  <include file="box_climb_world.xml"/>
</mujoco>
