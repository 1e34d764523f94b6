<!-- A four-link arm ALM was never tuned on, in the vertical x-z plane (hinges about -y, gravity
     -z), each joint behind a gearbox: gear ratios 100, 80, 60 and 40 with controls in [-0.5, 0.5]
     (so at most 50, 40, 30 and 20 N m), the rotors' reflected inertia as armature (0.05 to 0.01
     kg m^2), viscous damping (0.5 to 0.2 N m s/rad) and dry friction (MuJoCo's frictionloss,
     0.05 N m). Links 0.35, 0.3, 0.25 and 0.15 m of 2.5, 1.8, 1.0 and 0.4 kg. -->
<mujoco model="four-link-geared">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" axis="0 -1 0" limited="false" frictionloss="0.05"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.7 0.8 0.6 1"/>
    <motor ctrllimited="true" ctrlrange="-0.5 0.5"/>
  </default>
  <worldbody>
    <light pos="0 -3 3" dir="0 1 -1"/>
    <body name="link1">
      <joint name="j1" damping="0.5" armature="0.05"/>
      <inertial pos="0.175 0 0" mass="2.5" diaginertia="0.0255 0.0255 0.002"/>
      <geom fromto="0 0 0 0.35 0 0"/>
      <body name="link2" pos="0.35 0 0">
        <joint name="j2" damping="0.4" armature="0.03"/>
        <inertial pos="0.15 0 0" mass="1.8" diaginertia="0.0135 0.0135 0.001"/>
        <geom fromto="0 0 0 0.3 0 0"/>
        <body name="link3" pos="0.3 0 0">
          <joint name="j3" damping="0.3" armature="0.02"/>
          <inertial pos="0.125 0 0" mass="1.0" diaginertia="0.0052 0.0052 0.0005"/>
          <geom fromto="0 0 0 0.25 0 0"/>
          <body name="link4" pos="0.25 0 0">
            <joint name="j4" damping="0.2" armature="0.01"/>
            <inertial pos="0.075 0 0" mass="0.4" diaginertia="0.00075 0.00075 0.0001"/>
            <geom fromto="0 0 0 0.15 0 0"/>
            <site name="tip" pos="0.15 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="j1" joint="j1" gear="100"/>
    <motor name="j2" joint="j2" gear="80"/>
    <motor name="j3" joint="j3" gear="60"/>
    <motor name="j4" joint="j4" gear="40"/>
  </actuator>
</mujoco>
