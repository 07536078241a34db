<!-- stairs scene, plant variant. -->
<mujoco model="go1_stairs_plant">
  <include file="plant_options.xml"/>
  <include file="go1.xml"/>
  <include file="stairs_world.xml"/>
</mujoco>
