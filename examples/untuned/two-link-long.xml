<!-- A two-link arm ALM was never tuned on: longer and heavier than models/arm2.xml, in the
     vertical x-z plane (hinges about -y, gravity -z), geared motors (50:1, control in [-1, 1],
     so at most 50 N m), viscous joint damping and the reflected rotor inertia as armature.
     Links 0.9 m / 3 kg and 0.6 m / 1.2 kg, centres of mass at 0.4 and 0.3 m. -->
<mujoco model="two-link-long">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" axis="0 -1 0" damping="0.3" armature="0.01" limited="false"/>
    <geom type="capsule" size="0.025" contype="0" conaffinity="0" rgba="0.6 0.7 0.8 1"/>
    <motor gear="50" ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light pos="0 -3 3" dir="0 1 -1"/>
    <body name="upper">
      <joint name="shoulder"/>
      <inertial pos="0.4 0 0" mass="3" diaginertia="0.2025 0.2025 0.01"/>
      <geom fromto="0 0 0 0.9 0 0"/>
      <body name="fore" pos="0.9 0 0">
        <joint name="elbow"/>
        <inertial pos="0.3 0 0" mass="1.2" diaginertia="0.036 0.036 0.004"/>
        <geom fromto="0 0 0 0.6 0 0"/>
        <site name="tip" pos="0.6 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder"/>
    <motor name="elbow" joint="elbow"/>
  </actuator>
</mujoco>
