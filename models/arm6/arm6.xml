<!-- A six-joint arm written for wbmppi, on a table, with a 0.05 m block to push. Numbers from
     Universal Robots' published UR5e data: link lengths from its DH table (d1 0.1625, a2 0.425,
     a3 0.3922, d4 0.1333, d5 0.0997, d6 0.0996 m), link masses from its URDF-published inertial
     data (3.761, 8.058, 2.846, 1.37, 1.3, 0.365 kg; base 4 kg; inertias of solid cylinders of each
     link's size), joint torque limits from its
     datasheet (150 N m for the base, shoulder and elbow, 28 N m for the wrists). The chain is
     simplified: the shoulder, elbow and first wrist joints share one vertical plane (UR5e's
     sideways offsets are left out), and a 0.1 m pusher with a 0.02 m ball tip replaces a gripper.
     Zero angles point the arm straight up; the keyframe `home` holds the tip 0.03 m above the
     table, 0.35 m in front of the base. The table's top is the plane z = 0. Joint position servos
     (kp, and the joint's damping as kd) stand for the drives' own servo loop; armature for the
     gearboxes' reflected rotor inertia. -->
<mujoco model="arm6">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <default>
    <joint damping="100" armature="0.5" limited="true" range="-3.1416 3.1416"/>
    <geom contype="0" conaffinity="0" rgba="0.6 0.65 0.7 1"/>
    <position kp="2000" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true"
              forcerange="-150 150"/>
    <default class="wrist">
      <joint damping="5" armature="0.05"/>
      <position kp="100" forcerange="-28 28"/>
    </default>
  </default>
  <asset>
    <texture name="wood" type="2d" builtin="checker" width="256" height="256"
             rgb1="0.55 0.42 0.3" rgb2="0.5 0.38 0.27"/>
    <material name="table" texture="wood" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0.5 0 2.5" dir="0 0 -1" directional="true"/>
    <geom name="table" type="plane" size="1.2 1.2 0.05" material="table" contype="1"
          conaffinity="1" friction="0.5 0.005 0.0001"/>
    <body name="base" pos="0 0 0">
      <inertial pos="0 0 0.045" mass="4.0" diaginertia="0.0044 0.0044 0.0072"/>
      <geom type="cylinder" size="0.075 0.045" pos="0 0 0.045" rgba="0.3 0.3 0.35 1"/>
      <body name="shoulder_link" pos="0 0 0.1625">
        <joint name="shoulder_pan" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="3.761" diaginertia="0.0102 0.0102 0.0067"/>
        <geom type="cylinder" size="0.06 0.06"/>
        <body name="upper_arm_link" pos="0 0 0">
          <joint name="shoulder_lift" axis="0 1 0"/>
          <inertial pos="0 0 0.2125" mass="8.058" diaginertia="0.1337 0.1337 0.0151"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.425" size="0.055"/>
          <body name="forearm_link" pos="0 0 0.425">
            <joint name="elbow" axis="0 1 0" range="-2.8 2.8"/>
            <inertial pos="0 0 0.196" mass="2.846" diaginertia="0.0312 0.0312 0.0041"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.3922" size="0.04"/>
            <body name="wrist_1_link" pos="0 0 0.3922">
              <joint name="wrist_1" class="wrist" axis="0 1 0"/>
              <inertial pos="0 0 0.05" mass="1.37" diaginertia="0.0026 0.0026 0.0022"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.0997" size="0.04"/>
              <body name="wrist_2_link" pos="0 0 0.0997">
                <joint name="wrist_2" class="wrist" axis="0 0 1"/>
                <inertial pos="0 0 0.05" mass="1.3" diaginertia="0.0025 0.0025 0.0021"/>
                <geom type="capsule" fromto="0 0 0 0 0 0.0996" size="0.04"/>
                <body name="wrist_3_link" pos="0 0 0.0996">
                  <joint name="wrist_3" class="wrist" axis="0 1 0"/>
                  <inertial pos="0 0 0.06" mass="0.365" diaginertia="0.0013 0.0013 0.0002"/>
                  <geom type="cylinder" size="0.012 0.05" pos="0 0 0.05" rgba="0.8 0.8 0.8 1"/>
                  <geom name="pusher" type="sphere" size="0.02" pos="0 0 0.1" contype="1"
                        conaffinity="1" friction="0.3 0.005 0.0001" rgba="0.9 0.5 0.1 1"/>
                  <site name="tip" pos="0 0 0.1" size="0.005"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="block" pos="0.45 -0.125 0.025">
      <freejoint name="block"/>
      <geom name="block" type="box" size="0.025 0.025 0.025" mass="0.1" contype="1"
            conaffinity="1" friction="0.5 0.005 0.0001" rgba="0.2 0.5 0.9 1"/>
    </body>
  </worldbody>
  <actuator>
    <position name="shoulder_pan" joint="shoulder_pan"/>
    <position name="shoulder_lift" joint="shoulder_lift"/>
    <position name="elbow" joint="elbow" ctrlrange="-2.8 2.8"/>
    <position name="wrist_1" class="wrist" joint="wrist_1"/>
    <position name="wrist_2" class="wrist" joint="wrist_2"/>
    <position name="wrist_3" class="wrist" joint="wrist_3"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0.1231 2.156 0.8626 0 0  0.45 -0.125 0.025 1 0 0 0"
         ctrl="0 0.1231 2.156 0.8626 0 0"/>
  </keyframe>
</mujoco>
