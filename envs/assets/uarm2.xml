<!-- UArm II, the three-link planar arm of Siqueira & Terra (Table 1), SI units.
     Joints rotate about z; the arm moves in the horizontal xy-plane (gravity along -z does no work).
     Every joint has a motor and a brake (a joint equality constraint switched on by the environment).
     Inertial values here are the nominal Table 1 values; the environment overwrites them from its
     keyword arguments (load, mass/inertia/friction scales), so keep them equal to envs/params.py. -->
<mujoco model="uarm2">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="RK4"/>
  <visual><global offwidth="640" offheight="480"/></visual>
  <default>
    <joint type="hinge" axis="0 0 1" armature="0"/>
    <geom contype="0" conaffinity="0" rgba="0.3 0.5 0.8 1"/>
    <equality solref="0.002 1" solimp="0.9999 0.9999 0.001"/>
  </default>
  <asset>
    <!-- 32 × 32, not 256 × 256: the texture was 196 KB of a 215 KB model, and a batched env holds one model per
         instance (at 1024 instances the smaller model ran the rollout 1.8× faster); the checker looks the same -->
    <texture name="grid" type="2d" builtin="checker" rgb1=".9 .9 .9" rgb2=".8 .8 .8" width="32" height="32"/>
    <material name="grid" texture="grid" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="1 1 0.01" pos="0 0 -0.06" material="grid"/>
    <camera name="top" pos="0.25 0.15 1.4" xyaxes="1 0 0 0 1 0"/>
    <geom name="base" type="cylinder" size="0.04 0.03" pos="0 0 -0.03" rgba="0.2 0.2 0.2 1"/>
    <body name="link1">
      <joint name="joint1" damping="0.45"/>
      <inertial pos="0.096 0 0" mass="0.850" diaginertia="0.0075 0.0075 0.0075"/>
      <geom type="capsule" fromto="0 0 0 0.203 0 0" size="0.015"/>
      <body name="link2" pos="0.203 0 0">
        <joint name="joint2" damping="0.22"/>
        <inertial pos="0.096 0 0" mass="0.850" diaginertia="0.0075 0.0075 0.0075"/>
        <geom type="cylinder" size="0.022 0.02" rgba="0.8 0.4 0.2 1"/>
        <geom type="capsule" fromto="0 0 0.01 0.203 0 0.01" size="0.013"/>
        <body name="link3" pos="0.203 0 0">
          <joint name="joint3" damping="0.22"/>
          <inertial pos="0.077 0 0" mass="0.625" diaginertia="0.0060 0.0060 0.0060"/>
          <geom type="cylinder" size="0.02 0.025" pos="0 0 0.01" rgba="0.8 0.4 0.2 1"/>
          <geom type="capsule" fromto="0 0 0.02 0.203 0 0.02" size="0.011"/>
          <body name="payload" pos="0.203 0 0.02">
            <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
            <geom name="payload" type="sphere" size="0.02" rgba="0.9 0.7 0.1 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="brake1" joint1="joint1" polycoef="0 0 0 0 0" active="false"/>
    <joint name="brake2" joint1="joint2" polycoef="0 0 0 0 0" active="false"/>
    <joint name="brake3" joint1="joint3" polycoef="0 0 0 0 0" active="false"/>
  </equality>
  <actuator>
    <motor name="motor1" joint="joint1" ctrlrange="-6 6"/>
    <motor name="motor2" joint="joint2" ctrlrange="-4 4"/>
    <motor name="motor3" joint="joint3" ctrlrange="-2 2"/>
  </actuator>
</mujoco>
