<!-- Flat ground, planner variant: coarse step and a cheap contact solve for fast rollouts. -->
<mujoco model="go1_flat_planner">
  <option timestep="0.01" cone="pyramidal" solver="Newton" iterations="4" tolerance="1e-6"/>
  <include file="go1.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"/>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0 0.27 1 0 0 0  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8"
         ctrl="0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8"/>
  </keyframe>
</mujoco>
