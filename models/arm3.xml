<!-- A planar three-joint arm: the thesis's two-link arm (models/arm2.xml) with a third link, for
     the experiment layer's any-arm support. Three rigid links in the vertical x-z plane, hinges
     about -y (angles grow from +x towards +z, each relative to the previous link), one torque
     motor per joint, gravity -z. Links 0.4, 0.35 and 0.25 m long with 1.5, 1.0 and 0.5 kg, centre
     of mass at mid-link, I = m l^2 / 12 about it. Each joint has an armature of 0.02 kg m^2, the
     reflected inertia of a geared motor (a 2e-6 kg m^2 rotor behind a 100:1 gear): without it
     the light wrist (inverse inertia up to 315 /(kg m^2)) makes any damping gain above
     2 / (dt M^-1) = 6 N m s/rad unstable at dt = 1 ms; with it the limit is 48. The test in
     tests/sim_test.cpp checks the inverse dynamics against a planar recursive Newton-Euler
     computation of these numbers. No damping, no limits, no contacts. -->
<mujoco model="arm3">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" axis="0 -1 0" damping="0" armature="0.02" frictionloss="0" limited="false"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.7 0.7 0.8 1"/>
    <motor gear="1" ctrllimited="false"/>
  </default>
  <worldbody>
    <light pos="0 -2 2" dir="0 1 -1"/>
    <body name="link1">
      <joint name="shoulder"/>
      <inertial pos="0.2 0 0" mass="1.5" diaginertia="0.02 0.02 0.02"/>
      <geom fromto="0 0 0 0.4 0 0"/>
      <body name="link2" pos="0.4 0 0">
        <joint name="elbow"/>
        <inertial pos="0.175 0 0" mass="1" diaginertia="0.010208333333333333 0.010208333333333333 0.010208333333333333"/>
        <geom fromto="0 0 0 0.35 0 0"/>
        <body name="link3" pos="0.35 0 0">
          <joint name="wrist"/>
          <inertial pos="0.125 0 0" mass="0.5" diaginertia="0.0026041666666666665 0.0026041666666666665 0.0026041666666666665"/>
          <geom fromto="0 0 0 0.25 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder"/>
    <motor name="elbow" joint="elbow"/>
    <motor name="wrist" joint="wrist"/>
  </actuator>
</mujoco>
