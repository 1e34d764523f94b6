<!-- The thesis's planar two-joint arm (section 4.2.2): two rigid links in the vertical x-z plane,
     hinges about -y (angles grow from +x towards +z), one torque motor per joint, gravity -z.
     The inertias are explicit so that the closed form of alm/sim/two_link_arm.hpp (ArmParams'
     defaults) is exact: links 0.5 m long, 1 kg, centre of mass at mid-link, I = m l^2 / 12.
     No damping, no armature, no limits, no contacts. -->
<mujoco model="arm2">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" axis="0 -1 0" damping="0" armature="0" frictionloss="0" limited="false"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.7 0.7 0.8 1"/>
    <motor gear="1" ctrllimited="false"/>
  </default>
  <worldbody>
    <light pos="0 -2 2" dir="0 1 -1"/>
    <body name="link1">
      <joint name="shoulder"/>
      <inertial pos="0.25 0 0" mass="1" diaginertia="0.020833333333333333 0.020833333333333333 0.020833333333333333"/>
      <geom fromto="0 0 0 0.5 0 0"/>
      <body name="link2" pos="0.5 0 0">
        <joint name="elbow"/>
        <inertial pos="0.25 0 0" mass="1" diaginertia="0.020833333333333333 0.020833333333333333 0.020833333333333333"/>
        <geom fromto="0 0 0 0.5 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder"/>
    <motor name="elbow" joint="elbow"/>
  </actuator>
</mujoco>
