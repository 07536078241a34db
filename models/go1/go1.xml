<!-- Unitree Go1, written for wbmppi from published numbers: Unitree's masses, link lengths and joint
     limits, the PD gains of the paper's code; every value is in this file.
     Primitive collision geometry only; actuators are joint-position servos.
     PD: kp 55 N*m/rad from the position actuators, kd 3 N*m*s/rad as joint damping
     (MuJoCo integrates joint damping implicitly, which keeps dt = 0.01 s stable).
     Actuator order = Unitree motor order: FR, FL, RR, RL x (hip, thigh, calf). -->
<mujoco model="go1">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="go1">
      <joint damping="3" armature="0.01" frictionloss="0.2"/>
      <geom group="1" contype="1" conaffinity="0" condim="1" friction="0.6 0.005 0.0001" rgba="0.25 0.25 0.28 1"/>
      <position kp="55"/>
      <default class="hip">
        <joint axis="1 0 0" range="-0.863 0.863"/>
        <position ctrlrange="-0.863 0.863" forcerange="-23.7 23.7"/>
      </default>
      <default class="thigh">
        <joint axis="0 1 0" range="-0.686 4.501"/>
        <position ctrlrange="-0.686 4.501" forcerange="-23.7 23.7"/>
      </default>
      <default class="calf">
        <joint axis="0 1 0" range="-2.818 -0.888"/>
        <position ctrlrange="-2.818 -0.888" forcerange="-35.55 35.55"/>
      </default>
      <default class="foot">
        <geom type="sphere" size="0.023" condim="3" friction="0.8 0.02 0.01" rgba="0.1 0.1 0.1 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="trunk" pos="0 0 0.27" childclass="go1">
      <freejoint name="root"/>
      <inertial pos="0.0223 0.002 -0.0005" mass="5.204" diaginertia="0.0168 0.063 0.0717"/>
      <geom name="trunk" type="box" size="0.125 0.098 0.057" rgba="0.8 0.45 0.1 1"/>
      <site name="imu" pos="0 0 0"/>

      <body name="FR_hip" pos="0.1881 -0.04675 0">
        <inertial pos="-0.0049 -0.0076 -0.0001" mass="0.68" diaginertia="7.3e-4 4.7e-4 4.0e-4"/>
        <joint name="FR_hip_joint" class="hip"/>
        <geom type="cylinder" size="0.046 0.02" pos="0 -0.045 0" zaxis="0 1 0"/>
        <body name="FR_thigh" pos="0 -0.08 0">
          <inertial pos="-0.003 -0.0193 -0.0305" mass="1.009" diaginertia="4.8e-3 4.6e-3 7.1e-4"/>
          <joint name="FR_thigh_joint" class="thigh"/>
          <geom type="capsule" size="0.015" fromto="0 0 0 0 0 -0.2"/>
          <body name="FR_calf" pos="0 0 -0.213">
            <inertial pos="0.0043 0.001 -0.1462" mass="0.195862" diaginertia="1.5e-3 1.5e-3 3.6e-5"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom type="capsule" size="0.01" fromto="0 0 0 0 0 -0.19"/>
            <geom name="FR_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>

      <body name="FL_hip" pos="0.1881 0.04675 0">
        <inertial pos="-0.0049 0.0076 -0.0001" mass="0.68" diaginertia="7.3e-4 4.7e-4 4.0e-4"/>
        <joint name="FL_hip_joint" class="hip"/>
        <geom type="cylinder" size="0.046 0.02" pos="0 0.045 0" zaxis="0 1 0"/>
        <body name="FL_thigh" pos="0 0.08 0">
          <inertial pos="-0.003 0.0193 -0.0305" mass="1.009" diaginertia="4.8e-3 4.6e-3 7.1e-4"/>
          <joint name="FL_thigh_joint" class="thigh"/>
          <geom type="capsule" size="0.015" fromto="0 0 0 0 0 -0.2"/>
          <body name="FL_calf" pos="0 0 -0.213">
            <inertial pos="0.0043 0.001 -0.1462" mass="0.195862" diaginertia="1.5e-3 1.5e-3 3.6e-5"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom type="capsule" size="0.01" fromto="0 0 0 0 0 -0.19"/>
            <geom name="FL_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>

      <body name="RR_hip" pos="-0.1881 -0.04675 0">
        <inertial pos="0.0049 -0.0076 -0.0001" mass="0.68" diaginertia="7.3e-4 4.7e-4 4.0e-4"/>
        <joint name="RR_hip_joint" class="hip"/>
        <geom type="cylinder" size="0.046 0.02" pos="0 -0.045 0" zaxis="0 1 0"/>
        <body name="RR_thigh" pos="0 -0.08 0">
          <inertial pos="-0.003 -0.0193 -0.0305" mass="1.009" diaginertia="4.8e-3 4.6e-3 7.1e-4"/>
          <joint name="RR_thigh_joint" class="thigh"/>
          <geom type="capsule" size="0.015" fromto="0 0 0 0 0 -0.2"/>
          <body name="RR_calf" pos="0 0 -0.213">
            <inertial pos="0.0043 0.001 -0.1462" mass="0.195862" diaginertia="1.5e-3 1.5e-3 3.6e-5"/>
            <joint name="RR_calf_joint" class="calf"/>
            <geom type="capsule" size="0.01" fromto="0 0 0 0 0 -0.19"/>
            <geom name="RR_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>

      <body name="RL_hip" pos="-0.1881 0.04675 0">
        <inertial pos="0.0049 0.0076 -0.0001" mass="0.68" diaginertia="7.3e-4 4.7e-4 4.0e-4"/>
        <joint name="RL_hip_joint" class="hip"/>
        <geom type="cylinder" size="0.046 0.02" pos="0 0.045 0" zaxis="0 1 0"/>
        <body name="RL_thigh" pos="0 0.08 0">
          <inertial pos="-0.003 0.0193 -0.0305" mass="1.009" diaginertia="4.8e-3 4.6e-3 7.1e-4"/>
          <joint name="RL_thigh_joint" class="thigh"/>
          <geom type="capsule" size="0.015" fromto="0 0 0 0 0 -0.2"/>
          <body name="RL_calf" pos="0 0 -0.213">
            <inertial pos="0.0043 0.001 -0.1462" mass="0.195862" diaginertia="1.5e-3 1.5e-3 3.6e-5"/>
            <joint name="RL_calf_joint" class="calf"/>
            <geom type="capsule" size="0.01" fromto="0 0 0 0 0 -0.19"/>
            <geom name="RL_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="FR_hip" joint="FR_hip_joint" class="hip"/>
    <position name="FR_thigh" joint="FR_thigh_joint" class="thigh"/>
    <position name="FR_calf" joint="FR_calf_joint" class="calf"/>
    <position name="FL_hip" joint="FL_hip_joint" class="hip"/>
    <position name="FL_thigh" joint="FL_thigh_joint" class="thigh"/>
    <position name="FL_calf" joint="FL_calf_joint" class="calf"/>
    <position name="RR_hip" joint="RR_hip_joint" class="hip"/>
    <position name="RR_thigh" joint="RR_thigh_joint" class="thigh"/>
    <position name="RR_calf" joint="RR_calf_joint" class="calf"/>
    <position name="RL_hip" joint="RL_hip_joint" class="hip"/>
    <position name="RL_thigh" joint="RL_thigh_joint" class="thigh"/>
    <position name="RL_calf" joint="RL_calf_joint" class="calf"/>
  </actuator>
</mujoco>
