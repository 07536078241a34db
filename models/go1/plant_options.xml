<!-- Plant-model physics: fine step, elliptic friction cone, a converged contact solve. -->
<mujoco>
  <option timestep="0.002" cone="elliptic" impratio="10" solver="Newton" iterations="50" tolerance="1e-10"/>
</mujoco>
