<!-- A six-joint spatial arm ALM was never tuned on: base yaw (z), shoulder and elbow pitch (y),
     forearm roll (x), wrist pitch (y) and a flange roll (x), with joint limits, viscous damping,
     armature and dry friction (frictionloss 0.02 N m); links 0.32 and 0.28 m of 2.5 and 1.5 kg,
     a 0.12 m forearm stub of 0.6 kg, a 0.08 m wrist of 0.35 kg, and a 0.05 m flange of 0.2 kg whose
     centre of mass is off its axis; torques limited to 50, 50, 25, 6, 6, 2 N m. -->
<mujoco model="six-joint-spatial">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" limited="true" frictionloss="0.02"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.7 0.7 0.5 1"/>
  </default>
  <worldbody>
    <light pos="1 -2 3" dir="-0.3 0.6 -1"/>
    <geom type="cylinder" fromto="0 0 0 0 0 0.3" size="0.05"/>
    <body name="base" pos="0 0 0.3">
      <joint name="yaw" axis="0 0 1" range="-3 3" damping="0.3" armature="0.05"/>
      <inertial pos="0 0 0.03" mass="1.5" diaginertia="0.004 0.004 0.003"/>
      <body name="upper" pos="0 0 0.06">
        <joint name="shoulder" axis="0 1 0" range="-2.2 2.2" damping="0.3" armature="0.05"/>
        <inertial pos="0.16 0 0" mass="2.5" diaginertia="0.0015 0.022 0.022"/>
        <geom fromto="0 0 0 0.32 0 0"/>
        <body name="fore" pos="0.32 0 0">
          <joint name="elbow" axis="0 1 0" range="-2.6 2.6" damping="0.2" armature="0.03"/>
          <inertial pos="0.14 0 0" mass="1.5" diaginertia="0.0008 0.01 0.01"/>
          <geom fromto="0 0 0 0.28 0 0"/>
          <body name="stub" pos="0.28 0 0">
            <joint name="roll1" axis="1 0 0" range="-3 3" damping="0.05" armature="0.005"/>
            <inertial pos="0.06 0 0" mass="0.6" diaginertia="0.0004 0.0008 0.0008"/>
            <geom fromto="0 0 0 0.12 0 0"/>
            <body name="wrist" pos="0.12 0 0">
              <joint name="pitch" axis="0 1 0" range="-2 2" damping="0.05" armature="0.005"/>
              <inertial pos="0.04 0 0" mass="0.35" diaginertia="0.0002 0.0003 0.0003"/>
              <geom fromto="0 0 0 0.08 0 0"/>
              <body name="flange" pos="0.08 0 0">
                <joint name="roll2" axis="1 0 0" range="-3 3" damping="0.02" armature="0.002"/>
                <inertial pos="0.025 0.015 0.01" mass="0.2" diaginertia="0.0001 0.0001 0.0001"/>
                <geom fromto="0 0 0 0.05 0 0"/>
                <site name="tip" pos="0.05 0 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="yaw" joint="yaw" ctrllimited="true" ctrlrange="-50 50"/>
    <motor name="shoulder" joint="shoulder" ctrllimited="true" ctrlrange="-50 50"/>
    <motor name="elbow" joint="elbow" ctrllimited="true" ctrlrange="-25 25"/>
    <motor name="roll1" joint="roll1" ctrllimited="true" ctrlrange="-6 6"/>
    <motor name="pitch" joint="pitch" ctrllimited="true" ctrlrange="-6 6"/>
    <motor name="roll2" joint="roll2" ctrllimited="true" ctrlrange="-2 2"/>
  </actuator>
</mujoco>
