<!-- A five-joint spatial arm ALM was never tuned on: a base that turns about the vertical (z),
     a shoulder and an elbow that pitch (about y), a wrist that rolls about its forearm (x) and
     one that pitches (y); joint limits, viscous damping 0.2-0.05 N m s/rad, armature 0.02-0.002
     kg m^2, torques limited to 40, 40, 20, 5 and 5 N m. The upper arm rises from a 0.2 m column;
     links 0.35 and 0.3 m of 2.2 and 1.4 kg, a 0.1 m wrist of 0.5 kg and a 0.08 m hand of 0.3 kg
     whose centre of mass lies off its axis, so that the roll joint feels gravity. The site
     `tip` is the hand's end. -->
<mujoco model="five-joint-spatial">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" limited="true"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.8 0.6 0.7 1"/>
  </default>
  <worldbody>
    <light pos="1 -2 3" dir="-0.3 0.6 -1"/>
    <geom type="cylinder" fromto="0 0 0 0 0 0.2" size="0.04"/>
    <body name="base" pos="0 0 0.2">
      <joint name="yaw" axis="0 0 1" range="-2.5 2.5" damping="0.2" armature="0.02"/>
      <inertial pos="0 0 0.02" mass="1.0" diaginertia="0.002 0.002 0.002"/>
      <body name="upper" pos="0 0 0.05">
        <joint name="shoulder" axis="0 1 0" range="-2 2" damping="0.2" armature="0.02"/>
        <inertial pos="0.17 0 0" mass="2.2" diaginertia="0.001 0.023 0.023"/>
        <geom fromto="0 0 0 0.35 0 0"/>
        <body name="fore" pos="0.35 0 0">
          <joint name="elbow" axis="0 1 0" range="-2.5 2.5" damping="0.1" armature="0.01"/>
          <inertial pos="0.14 0 0" mass="1.4" diaginertia="0.0006 0.011 0.011"/>
          <geom fromto="0 0 0 0.3 0 0"/>
          <body name="wrist" pos="0.3 0 0">
            <joint name="roll" axis="1 0 0" range="-3 3" damping="0.05" armature="0.002"/>
            <inertial pos="0.05 0 0" mass="0.5" diaginertia="0.0002 0.0005 0.0005"/>
            <geom fromto="0 0 0 0.1 0 0"/>
            <body name="hand" pos="0.1 0 0">
              <joint name="pitch" axis="0 1 0" range="-2 2" damping="0.05" armature="0.002"/>
              <inertial pos="0.04 0.02 0" mass="0.3" diaginertia="0.0002 0.0003 0.0003"/>
              <geom fromto="0 0 0 0.08 0 0"/>
              <site name="tip" pos="0.08 0 0"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="yaw" joint="yaw" ctrllimited="true" ctrlrange="-40 40"/>
    <motor name="shoulder" joint="shoulder" ctrllimited="true" ctrlrange="-40 40"/>
    <motor name="elbow" joint="elbow" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="roll" joint="roll" ctrllimited="true" ctrlrange="-5 5"/>
    <motor name="pitch" joint="pitch" ctrllimited="true" ctrlrange="-5 5"/>
  </actuator>
</mujoco>
