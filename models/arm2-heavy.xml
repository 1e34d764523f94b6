<!-- Held-out physics for the arm experiment: the two-joint arm of
     models/arm2.xml with heavier links (2 kg and 1.5 kg instead of 1 kg each, I = m l^2 / 12
     about mid-link) and viscous joint damping of 0.2 N m s/rad. No strategy or parameter of
     ALM was tuned on it; it checks that a result on arm2.xml is not an artefact of that arm. -->
<mujoco model="arm2-heavy">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" axis="0 -1 0" damping="0.2" armature="0" frictionloss="0" limited="false"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" rgba="0.7 0.7 0.8 1"/>
    <motor gear="1" ctrllimited="false"/>
  </default>
  <worldbody>
    <light pos="0 -2 2" dir="0 1 -1"/>
    <body name="link1">
      <joint name="shoulder"/>
      <inertial pos="0.25 0 0" mass="2" diaginertia="0.041666666666666664 0.041666666666666664 0.041666666666666664"/>
      <geom fromto="0 0 0 0.5 0 0"/>
      <body name="link2" pos="0.5 0 0">
        <joint name="elbow"/>
        <inertial pos="0.25 0 0" mass="1.5" diaginertia="0.03125 0.03125 0.03125"/>
        <geom fromto="0 0 0 0.5 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder"/>
    <motor name="elbow" joint="elbow"/>
  </actuator>
</mujoco>
