<!-- rough scene, plant variant. -->
<mujoco model="go1_rough_plant">
  <include file="plant_options.xml"/>
  <include file="go1.xml"/>
  <include file="rough_world.xml"/>
</mujoco>
