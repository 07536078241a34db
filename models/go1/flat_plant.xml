<!-- flat scene, plant variant. -->
<mujoco model="go1_flat_plant">
  <include file="plant_options.xml"/>
  <include file="go1.xml"/>
  <include file="flat_world.xml"/>
</mujoco>
