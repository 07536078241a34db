<!-- The Go2 in the Go1's box push planar scene (../go1/box_push_planar_world.xml: the worlds hold no robot, and the
     two robots share the standing pose its keyframe sets), planner variant. -->
<mujoco model="go2_box_push_planar_planner">
  <include file="../go1/planner_options.xml"/>
  <include file="go2.xml"/>
  <include file="../go1/box_push_planar_world.xml"/>
</mujoco>
