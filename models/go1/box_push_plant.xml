<!-- box push scene, plant variant. -->
<mujoco model="go1_box_push_plant">
  <include file="plant_options.xml"/>
  <include file="go1.xml"/>
  <include file="box_push_world.xml"/>
</mujoco>
