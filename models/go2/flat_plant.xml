<!-- The Go2 in the Go1's flat scene (../go1/flat_world.xml: the worlds hold no robot, and the
     two robots share the standing pose its keyframe sets), plant variant. -->
<mujoco model="go2_flat_plant">
  <include file="../go1/plant_options.xml"/>
  <include file="go2.xml"/>
  <include file="../go1/flat_world.xml"/>
</mujoco>
