<!-- A gantry ALM was never tuned on: a horizontal slide along x (a 3 kg carriage on a rail,
     viscous friction 8 N s/m) carrying a two-link arm that turns about the vertical (links 0.3 m /
     1.5 kg and 0.25 m / 0.8 kg): metres and radians, newtons and newton-metres in one learner.
     Gravity does no work on these joints. Forces limited to 80 N, torques to 10 and 5 N m. -->
<mujoco model="gantry-two-link">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.8 0.7 0.7 1"/>
  </default>
  <worldbody>
    <light pos="0 -2 3" dir="0 0.5 -1"/>
    <body name="carriage">
      <joint name="rail" type="slide" axis="1 0 0" damping="8" armature="0.2" limited="true" range="-0.5 0.5"/>
      <inertial pos="0 0 0" mass="3" diaginertia="0.01 0.01 0.01"/>
      <geom type="box" size="0.08 0.06 0.03"/>
      <body name="link1" pos="0 0 0.05">
        <joint name="j1" type="hinge" axis="0 0 1" damping="0.1" armature="0.01"/>
        <inertial pos="0.15 0 0" mass="1.5" diaginertia="0.001 0.01125 0.01125"/>
        <geom fromto="0 0 0 0.3 0 0"/>
        <body name="link2" pos="0.3 0 0">
          <joint name="j2" type="hinge" axis="0 0 1" damping="0.05" armature="0.005"/>
          <inertial pos="0.125 0 0" mass="0.8" diaginertia="0.0005 0.0042 0.0042"/>
          <geom fromto="0 0 0 0.25 0 0"/>
          <site name="tip" pos="0.25 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="rail" joint="rail" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="j1" joint="j1" ctrllimited="true" ctrlrange="-10 10"/>
    <motor name="j2" joint="j2" ctrllimited="true" ctrlrange="-5 5"/>
  </actuator>
</mujoco>
