<!-- A ball to dribble: 0.2 m across, 0.4 kg (about a size-4 football), 0.6 m ahead of the robot;
     scene.objects may change its pose, size, mass and friction. Every contact of the ball has
     condim 6, so its rolling is resisted: rolling friction 0.02 m slows it at 5/7 g 0.02 / 0.1 =
     1.4 m/s^2 (a ball on grass; a 1 m/s kick rolls about 0.36 m). -->
<mujoco>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="128" height="128"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.32 0.34" rgb2="0.42 0.44 0.46" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4" texuniform="true" reflectance="0.05"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" material="grid" size="0 0 0.05" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"/>
    <body name="ball" pos="0.6 0 0.1">
      <freejoint name="ball"/>
      <geom name="ball" type="sphere" size="0.1" mass="0.4" contype="1" conaffinity="1" condim="6" friction="0.5 0.005 0.02" rgba="0.9 0.9 0.9 1"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0 0.27 1 0 0 0  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0.6 0 0.1 1 0 0 0"
         ctrl="0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8"/>
  </keyframe>
</mujoco>
