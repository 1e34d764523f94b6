<!-- A three-link arm ALM was never tuned on, in the vertical x-z plane (hinges about -y, gravity
     -z), whose tip draws a figure-eight: links 0.45, 0.35 and 0.2 m of 2, 1.2 and 0.5 kg (uniform
     rods), joint damping 0.2 N m s/rad, armature 0.01 kg m^2, torques limited to 25 N m. -->
<mujoco model="three-link-vertical">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" axis="0 -1 0" damping="0.2" armature="0.01" limited="false"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.6 0.8 0.8 1"/>
    <motor gear="1" ctrllimited="true" ctrlrange="-25 25"/>
  </default>
  <worldbody>
    <light pos="0 -3 3" dir="0 1 -1"/>
    <body name="link1">
      <joint name="j1"/>
      <inertial pos="0.225 0 0" mass="2" diaginertia="0.002 0.03375 0.03375"/>
      <geom fromto="0 0 0 0.45 0 0"/>
      <body name="link2" pos="0.45 0 0">
        <joint name="j2"/>
        <inertial pos="0.175 0 0" mass="1.2" diaginertia="0.001 0.01225 0.01225"/>
        <geom fromto="0 0 0 0.35 0 0"/>
        <body name="link3" pos="0.35 0 0">
          <joint name="j3"/>
          <inertial pos="0.1 0 0" mass="0.5" diaginertia="0.0003 0.001667 0.001667"/>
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
