<!-- Planner-model physics: coarse step, linearised (pyramidal) friction cone, a cheap contact solve. -->
<mujoco>
  <option timestep="0.01" cone="pyramidal" solver="Newton" iterations="4" tolerance="1e-6"/>
</mujoco>
