<!-- The Go2 in the Go1's box climb scene (../go1/box_climb_world.xml: the worlds hold no robot, and the
     two robots share the standing pose its keyframe sets), planner variant. -->
<mujoco model="go2_box_climb_planner">
  <include file="../go1/planner_options.xml"/>
  <include file="go2.xml"/>
  <include file="../go1/box_climb_world.xml"/>
</mujoco>
