<!-- A free box to push. Size, mass, friction and start pose come from the config (scene.box). The box
     collides with the robot (its own geom friction, combined by MuJoCo's larger-of-the-two rule) and
     with the floor through the explicit pair box_floor, whose friction is scene.box.friction exactly;
     the floor is excluded from the box's other contacts so that the pair is the only box-floor contact. -->
<mujoco>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="128" height="128"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.32 0.34" rgb2="0.42 0.44 0.46" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4" texuniform="true" reflectance="0.05"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" material="grid" size="0 0 0.05" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"/>
    <body name="box" pos="1 0 0.18">
      <freejoint name="box"/>
      <geom name="box" type="box" size="0.18 0.18 0.18" mass="3.5" contype="1" conaffinity="1" condim="3" friction="0.1 0.005 0.0001" rgba="0.55 0.45 0.35 1"/>
    </body>
  </worldbody>
  <contact>
    <pair name="box_floor" geom1="box" geom2="floor" condim="3" friction="0.8 0.8 0.005 0.0001 0.0001"/>
    <exclude body1="world" body2="box"/>
  </contact>
  <keyframe>
    <key name="home" qpos="0 0 0.27 1 0 0 0  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  1 0 0.18 1 0 0 0"
         ctrl="0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8"/>
  </keyframe>
</mujoco>
