<!-- A straight staircase of 4 steps and a landing; rise, run, start and width come from scene.stairs (the
     loader overwrites these placeholder sizes). -->
<mujoco>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="128" height="128"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.32 0.34" rgb2="0.42 0.44 0.46" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4" texuniform="true" reflectance="0.05"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" material="grid" size="0 0 0.05" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"/>
    <geom name="step0" type="box" size="0.5 0.6 0.075" pos="1.50 0 0.075" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001" rgba="0.5 0.5 0.55 1"/>
    <geom name="step1" type="box" size="0.5 0.6 0.150" pos="1.60 0 0.150" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001" rgba="0.5 0.5 0.55 1"/>
    <geom name="step2" type="box" size="0.5 0.6 0.225" pos="1.70 0 0.225" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001" rgba="0.5 0.5 0.55 1"/>
    <geom name="step3" type="box" size="0.5 0.6 0.300" pos="1.80 0 0.300" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001" rgba="0.5 0.5 0.55 1"/>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0 0.27 1 0 0 0  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8"
         ctrl="0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8"/>
  </keyframe>
</mujoco>
