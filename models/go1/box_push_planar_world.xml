<!-- The box push scene's free box as a planner model sees it in fewer coordinates: the box slides on
     the floor along x and y and turns about the vertical (3 dofs instead of 6) at its resting
     height, and its floor contact is replaced by dry friction on those joints, which the scene sets
     from scene.box (friction x weight on the slides, that force at the base's mean lever arm on the
     hinge). It still collides with the robot. The plant keeps the free box (box_push_world.xml);
     the loop maps the plant's box onto these joints (include/wbmppi/plant/state_map.h). -->
<mujoco>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="128" height="128"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.32 0.34" rgb2="0.42 0.44 0.46" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4" texuniform="true" reflectance="0.05"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" material="grid" size="0 0 0.05" contype="0" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"/>
    <body name="box" pos="0 0 0.18">
      <joint name="box_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="box_y" type="slide" axis="0 1 0" damping="0" armature="0"/>
      <joint name="box_yaw" type="hinge" axis="0 0 1" damping="0" armature="0"/>
      <geom name="box" type="box" size="0.18 0.18 0.18" mass="3.5" contype="1" conaffinity="1" condim="3" friction="0.1 0.005 0.0001" rgba="0.55 0.45 0.35 1"/>
    </body>
  </worldbody>
  <contact>
    <exclude body1="world" body2="box"/>
  </contact>
  <keyframe>
    <key name="home" qpos="0 0 0.27 1 0 0 0  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  1 0 0"
         ctrl="0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8  0 0.9 -1.8"/>
  </keyframe>
</mujoco>
