<!-- The Go2 in the Go1's flat scene (../go1/flat_world.xml: the worlds hold no robot, and the
     two robots share the standing pose its keyframe sets), planner variant. -->
<mujoco model="go2_flat_planner">
  <include file="../go1/planner_options.xml"/>
  <include file="go2.xml"/>
  <include file="../go1/flat_world.xml"/>
</mujoco>
