<!-- A SCARA-like arm ALM was never tuned on, with a slide joint: two hinges about the vertical
     (z), a vertical slide that lifts the tool against gravity (metres and newtons), and a tool
     hinge about z. Links 0.4 m / 4 kg and 0.3 m / 2.5 kg, a 1.5 kg quill, a 0.4 kg tool whose
     centre of mass is 5 cm off its axis; damping on every joint (the slide's 5 N s/m), forces
     limited to 60, 30, 60 N and 3 N m. -->
<mujoco model="scara-slide">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.002" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <geom type="capsule" size="0.025" contype="0" conaffinity="0" rgba="0.6 0.6 0.8 1"/>
  </default>
  <worldbody>
    <light pos="0 -2 3" dir="0 0.5 -1"/>
    <geom type="cylinder" fromto="0 0 0 0 0 0.5" size="0.05"/>
    <body name="link1" pos="0 0 0.5">
      <joint name="j1" type="hinge" axis="0 0 1" damping="0.5" armature="0.02"/>
      <inertial pos="0.2 0 0" mass="4" diaginertia="0.005 0.055 0.055"/>
      <geom fromto="0 0 0 0.4 0 0"/>
      <body name="link2" pos="0.4 0 0">
        <joint name="j2" type="hinge" axis="0 0 1" damping="0.3" armature="0.01"/>
        <inertial pos="0.15 0 0" mass="2.5" diaginertia="0.003 0.02 0.02"/>
        <geom fromto="0 0 0 0.3 0 0"/>
        <body name="quill" pos="0.3 0 0">
          <joint name="lift" type="slide" axis="0 0 1" damping="5" armature="0.1" limited="true" range="-0.2 0.1"/>
          <inertial pos="0 0 -0.1" mass="1.5" diaginertia="0.005 0.005 0.0005"/>
          <geom fromto="0 0 0 0 0 -0.2"/>
          <body name="tool" pos="0 0 -0.2">
            <joint name="j4" type="hinge" axis="0 0 1" damping="0.05" armature="0.002"/>
            <inertial pos="0.05 0 -0.02" mass="0.4" diaginertia="0.0004 0.0004 0.0002"/>
            <geom fromto="0 0 0 0.08 0 0"/>
            <site name="tip" pos="0.08 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="j1" joint="j1" ctrllimited="true" ctrlrange="-60 60"/>
    <motor name="j2" joint="j2" ctrllimited="true" ctrlrange="-30 30"/>
    <motor name="lift" joint="lift" ctrllimited="true" ctrlrange="-60 60"/>
    <motor name="j4" joint="j4" ctrllimited="true" ctrlrange="-3 3"/>
  </actuator>
</mujoco>
