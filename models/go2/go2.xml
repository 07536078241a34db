<!-- Unitree Go2, written for wbmppi from the published numbers of Unitree's URDF (as MuJoCo
     Menagerie's unitree_go2 carries them): link masses (trunk 6.921 kg, hip 0.678, thigh 1.152,
     calf 0.241), hip positions (+-0.1934, +-0.0465) m, the thigh joint 0.0955 m out along y, thigh
     and calf 0.213 m, foot spheres of 0.022 m, joint ranges (abduction +-1.0472, front thigh
     -1.5708 .. 3.4907, rear thigh -0.5236 .. 4.5379, knee -2.7227 .. -0.83776 rad), torque limits
     23.7 N*m (hip, thigh) and 45.43 N*m (knee), armature 0.01, friction loss 0.2, and the standing
     pose (0, 0.9, -1.8) per leg with the trunk at 0.27 m.
     Ours, not published: the trunk's collision box (0.30 x 0.12 x 0.11 m: inside the hips, whose
     motors stick out, as the Go1's), every inertia (uniform boxes and rods of the published masses),
     the capsules' radii, and the servo gains kp 66 N*m/rad, kd 3.6 N*m*s/rad: the Go1's 55 and 3
     scaled by the two robots' mass ratio (15.2 / 12.7 kg; same link lengths, so the same stance
     stiffness per unit weight). kd is modelled as joint damping (MuJoCo integrates it
     implicitly: stable at dt = 0.01 s) and stands for the published passive damping of 2 plus the
     servo's. Measured with `wbmppi eval CONFIG --trials 10` (seeds 1-10): kd 2 and kp 55 walked
     7/10 (slow, short of the goal); the Go1's 55 / 3 walked 8/10, pushed 9/10, climbed 6/10;
     these gains walk 9/10, push 10/10, climb 5/10 (docs/ROBOTS.md).
     Primitive collision geometry only. Actuator order = Unitree motor order (rt/lowcmd slots 0-11):
     FR, FL, RR, RL x (hip, thigh, calf). -->
<mujoco model="go2">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="go2">
      <joint damping="3.6" armature="0.01" frictionloss="0.2"/>
      <geom group="1" contype="1" conaffinity="0" condim="1" friction="0.6 0.005 0.0001" rgba="0.2 0.2 0.22 1"/>
      <position kp="66"/>
      <default class="hip">
        <joint axis="1 0 0" range="-1.0472 1.0472"/>
        <position ctrlrange="-1.0472 1.0472" forcerange="-23.7 23.7"/>
      </default>
      <default class="thigh_front">
        <joint axis="0 1 0" range="-1.5708 3.4907"/>
        <position ctrlrange="-1.5708 3.4907" forcerange="-23.7 23.7"/>
      </default>
      <default class="thigh_rear">
        <joint axis="0 1 0" range="-0.5236 4.5379"/>
        <position ctrlrange="-0.5236 4.5379" forcerange="-23.7 23.7"/>
      </default>
      <default class="calf">
        <joint axis="0 1 0" range="-2.7227 -0.83776"/>
        <position ctrlrange="-2.7227 -0.83776" forcerange="-45.43 45.43"/>
      </default>
      <default class="foot">
        <geom type="sphere" size="0.022" condim="3" friction="0.8 0.02 0.01" rgba="0.1 0.1 0.1 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="trunk" pos="0 0 0.27" childclass="go2">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="6.921" diaginertia="0.0153 0.0903 0.0916"/>
      <geom name="trunk" type="box" size="0.15 0.06 0.055" rgba="0.75 0.75 0.78 1"/>
      <site name="imu" pos="0 0 0"/>

      <body name="FR_hip" pos="0.1934 -0.0465 0">
        <inertial pos="-0.0054 -0.0019 0" mass="0.678" diaginertia="4.5e-4 7.2e-4 4.5e-4"/>
        <joint name="FR_hip_joint" class="hip"/>
        <geom type="cylinder" size="0.046 0.02" pos="0 -0.045 0" zaxis="0 1 0"/>
        <body name="FR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.0037 0.0205 -0.0380" mass="1.152" diaginertia="4.4e-3 4.4e-3 8.0e-4"/>
          <joint name="FR_thigh_joint" class="thigh_front"/>
          <geom type="capsule" size="0.016" fromto="0 0 0 0 0 -0.2"/>
          <body name="FR_calf" pos="0 0 -0.213">
            <inertial pos="0.0055 0 -0.1050" mass="0.241" diaginertia="9.1e-4 9.1e-4 1.5e-5"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom type="capsule" size="0.011" fromto="0 0 0 0 0 -0.19"/>
            <geom name="FR_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
      <body name="FL_hip" pos="0.1934 0.0465 0">
        <inertial pos="-0.0054 0.0019 0" mass="0.678" diaginertia="4.5e-4 7.2e-4 4.5e-4"/>
        <joint name="FL_hip_joint" class="hip"/>
        <geom type="cylinder" size="0.046 0.02" pos="0 0.045 0" zaxis="0 1 0"/>
        <body name="FL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.0037 -0.0205 -0.0380" mass="1.152" diaginertia="4.4e-3 4.4e-3 8.0e-4"/>
          <joint name="FL_thigh_joint" class="thigh_front"/>
          <geom type="capsule" size="0.016" fromto="0 0 0 0 0 -0.2"/>
          <body name="FL_calf" pos="0 0 -0.213">
            <inertial pos="0.0055 0 -0.1050" mass="0.241" diaginertia="9.1e-4 9.1e-4 1.5e-5"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom type="capsule" size="0.011" fromto="0 0 0 0 0 -0.19"/>
            <geom name="FL_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.1934 -0.0465 0">
        <inertial pos="0.0054 -0.0019 0" mass="0.678" diaginertia="4.5e-4 7.2e-4 4.5e-4"/>
        <joint name="RR_hip_joint" class="hip"/>
        <geom type="cylinder" size="0.046 0.02" pos="0 -0.045 0" zaxis="0 1 0"/>
        <body name="RR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.0037 0.0205 -0.0380" mass="1.152" diaginertia="4.4e-3 4.4e-3 8.0e-4"/>
          <joint name="RR_thigh_joint" class="thigh_rear"/>
          <geom type="capsule" size="0.016" fromto="0 0 0 0 0 -0.2"/>
          <body name="RR_calf" pos="0 0 -0.213">
            <inertial pos="0.0055 0 -0.1050" mass="0.241" diaginertia="9.1e-4 9.1e-4 1.5e-5"/>
            <joint name="RR_calf_joint" class="calf"/>
            <geom type="capsule" size="0.011" fromto="0 0 0 0 0 -0.19"/>
            <geom name="RR_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.1934 0.0465 0">
        <inertial pos="0.0054 0.0019 0" mass="0.678" diaginertia="4.5e-4 7.2e-4 4.5e-4"/>
        <joint name="RL_hip_joint" class="hip"/>
        <geom type="cylinder" size="0.046 0.02" pos="0 0.045 0" zaxis="0 1 0"/>
        <body name="RL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.0037 -0.0205 -0.0380" mass="1.152" diaginertia="4.4e-3 4.4e-3 8.0e-4"/>
          <joint name="RL_thigh_joint" class="thigh_rear"/>
          <geom type="capsule" size="0.016" fromto="0 0 0 0 0 -0.2"/>
          <body name="RL_calf" pos="0 0 -0.213">
            <inertial pos="0.0055 0 -0.1050" mass="0.241" diaginertia="9.1e-4 9.1e-4 1.5e-5"/>
            <joint name="RL_calf_joint" class="calf"/>
            <geom type="capsule" size="0.011" fromto="0 0 0 0 0 -0.19"/>
            <geom name="RL_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="FR_hip" joint="FR_hip_joint" class="hip"/>
    <position name="FR_thigh" joint="FR_thigh_joint" class="thigh_front"/>
    <position name="FR_calf" joint="FR_calf_joint" class="calf"/>
    <position name="FL_hip" joint="FL_hip_joint" class="hip"/>
    <position name="FL_thigh" joint="FL_thigh_joint" class="thigh_front"/>
    <position name="FL_calf" joint="FL_calf_joint" class="calf"/>
    <position name="RR_hip" joint="RR_hip_joint" class="hip"/>
    <position name="RR_thigh" joint="RR_thigh_joint" class="thigh_rear"/>
    <position name="RR_calf" joint="RR_calf_joint" class="calf"/>
    <position name="RL_hip" joint="RL_hip_joint" class="hip"/>
    <position name="RL_thigh" joint="RL_thigh_joint" class="thigh_rear"/>
    <position name="RL_calf" joint="RL_calf_joint" class="calf"/>
  </actuator>
</mujoco>
