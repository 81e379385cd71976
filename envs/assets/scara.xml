<!-- Two-joint SCARA of Lin & Brandt (Section V), converted to SI
     (1 oz = 0.028349523125 kg, 1 in = 0.0254 m). Horizontal: G = 0.
     m1 = 13.86 oz, m2 = 3.33 oz, J1 = 62.39 oz·in², J2 = 16.70 oz·in², r1 = 6.12 in, r2 = 3.22 in,
     l1 = 8 in, l2 = 6 in, b1 = 0.2 and b2 = 0.5 oz·in²/s. The load (m_L = 10ε oz, J_L = 60ε² oz·in²)
     sits at the end of link 2; the environment sets it at each reset. -->
<mujoco model="scara">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="RK4"/>
  <visual><global offwidth="640" offheight="480"/></visual>
  <default>
    <joint type="hinge" axis="0 0 1" armature="0"/>
    <geom contype="0" conaffinity="0" rgba="0.4 0.6 0.4 1"/>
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
    <camera name="top" pos="0.15 0.05 1.1" xyaxes="1 0 0 0 1 0"/>
    <geom name="base" type="cylinder" size="0.03 0.03" pos="0 0 -0.03" rgba="0.2 0.2 0.2 1"/>
    <body name="link1">
      <joint name="joint1" damping="3.65800e-06"/>
      <inertial pos="0.155448 0 0" mass="0.392924" diaginertia="0.00114111 0.00114111 0.00114111"/>
      <geom type="capsule" fromto="0 0 0 0.2032 0 0" size="0.012"/>
      <body name="link2" pos="0.2032 0 0">
        <joint name="joint2" damping="9.14499e-06"/>
        <inertial pos="0.081788 0 0" mass="0.0944039" diaginertia="0.000305443 0.000305443 0.000305443"/>
        <geom type="cylinder" size="0.018 0.02" rgba="0.8 0.4 0.2 1"/>
        <geom type="capsule" fromto="0 0 0.01 0.1524 0 0.01" size="0.01"/>
        <body name="payload" pos="0.1524 0 0.01">
          <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
          <geom name="payload" type="sphere" size="0.015" rgba="0.9 0.7 0.1 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="brake1" joint1="joint1" polycoef="0 0 0 0 0" active="false"/>
    <joint name="brake2" joint1="joint2" polycoef="0 0 0 0 0" active="false"/>
  </equality>
  <actuator>
    <motor name="motor1" joint="joint1" ctrlrange="-0.5 0.5"/>
    <motor name="motor2" joint="joint2" ctrlrange="-0.2 0.2"/>
  </actuator>
</mujoco>
