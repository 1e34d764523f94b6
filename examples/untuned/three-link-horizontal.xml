<!-- A three-link arm ALM was never tuned on, moving in a horizontal plane (hinges about +z), so
     gravity does no work: the torques are inertia, Coriolis and damping alone. Links 0.3, 0.25
     and 0.2 m of 2, 1.2 and 0.6 kg (uniform rods: centre of mass at mid-link, I = m l^2 / 12),
     joint damping 0.1 N m s/rad, armature 0.005 kg m^2, torques limited to 15 N m. The site
     `tip` at the end of the last link draws the movement. -->
<mujoco model="three-link-horizontal">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" axis="0 0 1" damping="0.1" armature="0.005" limited="false"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.8 0.7 0.6 1"/>
    <motor gear="1" ctrllimited="true" ctrlrange="-15 15"/>
  </default>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <body name="link1">
      <joint name="j1"/>
      <inertial pos="0.15 0 0" mass="2" diaginertia="0.001 0.015 0.015"/>
      <geom fromto="0 0 0 0.3 0 0"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="j2"/>
        <inertial pos="0.125 0 0" mass="1.2" diaginertia="0.0006 0.00625 0.00625"/>
        <geom fromto="0 0 0 0.25 0 0"/>
        <body name="link3" pos="0.25 0 0">
          <joint name="j3"/>
          <inertial pos="0.1 0 0" mass="0.6" diaginertia="0.0003 0.002 0.002"/>
          <geom fromto="0 0 0 0.2 0 0"/>
          <site name="tip" pos="0.2 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="j1" joint="j1"/>
    <motor name="j2" joint="j2"/>
    <motor name="j3" joint="j3"/>
  </actuator>
</mujoco>
