<!-- A 7-DOF manipulator modelled on the Franka Emika Panda (without its hand).

     Sources:
     * Kinematics, joint limits and torque limits: Franka Emika, "Robot and interface
       specifications" (Franka Control Interface documentation): the modified Denavit-Hartenberg
       parameters (a, d, alpha) = J1 (0, 0.333, 0), J2 (0, 0, -pi/2), J3 (0, 0.316, pi/2),
       J4 (0.0825, 0, pi/2), J5 (-0.0825, 0.384, -pi/2), J6 (0, 0, pi/2), J7 (0.088, 0, pi/2),
       flange (0, 0.107, 0); each body below sits at (a, -sin(alpha) d, cos(alpha) d) in its
       parent, turned by alpha about the parent's x axis, and turns about its own z axis.
       Limits q_max = (2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973) rad,
       q_min = (-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973) rad,
       |tau| <= (87, 87, 87, 87, 12, 12, 12) N m.
     * Masses, centres of mass and inertias (in each link's frame, fullinertia = Ixx Iyy Izz Ixy
       Ixz Iyz): C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic
       identification of the Franka Emika Panda robot with retrieval of feasible parameters using
       penalty-based optimization", IEEE Robotics and Automation Letters 4(4), 2019 (the values
       Franka distributes in franka_description's inertial.yaml).
     * Not from the sources (ALM's choices, so that the dynamics are not the rigid-body textbook
       case): armature 0.1 kg m^2 on joints 1-4 and 0.05 on 5-7 (of the order of a harmonic-drive
       joint's reflected rotor inertia), viscous damping 0.5 and 0.2 N m s/rad, dry friction
       (frictionloss) 0.3 and 0.1 N m, of the order of the Panda's identified friction (Gaz et
       al., section V). The identified friction model itself (a sigmoid per joint) is not
       MuJoCo's and is not used.

     Geometry: primitive capsules from each body's origin to its child's, visual only (no
     contacts: self-collision and the floor are not modelled). The site "flange" is the arm's
     tip, where the Cartesian movements of configs/arm7.toml are given.
     tests/sim_test.cpp checks mj_inverse against an independent recursive Newton-Euler
     computation of these numbers (friction and limits off) and the forward/inverse identity. -->
<mujoco model="arm7">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81" solver="Newton" tolerance="1e-10" iterations="50"/>
  <default>
    <joint type="hinge" axis="0 0 1" limited="true" armature="0.1" damping="0.5" frictionloss="0.3"/>
    <geom type="capsule" size="0.045" contype="0" conaffinity="0" rgba="0.85 0.85 0.88 1"/>
    <motor gear="1" ctrllimited="true" ctrlrange="-87 87"/>
    <default class="wrist">
      <joint armature="0.05" damping="0.2" frictionloss="0.1"/>
      <geom size="0.035"/>
      <motor ctrlrange="-12 12"/>
    </default>
  </default>
  <worldbody>
    <light pos="0 -2 2.5" dir="0 1 -1"/>
    <geom name="base" fromto="0 0 0 0 0 0.333" size="0.06" rgba="0.3 0.3 0.32 1"/>
    <body name="link1" pos="0 0 0.333">
      <joint name="joint1" range="-2.8973 2.8973"/>
      <inertial mass="4.970684" pos="0.003875 0.002081 -0.04762" fullinertia="0.70337 0.70661 0.009117 -0.000139 0.006772 0.019169"/>
      <geom type="sphere" size="0.06"/>
      <body name="link2" quat="1 -1 0 0">
        <joint name="joint2" range="-1.7628 1.7628"/>
        <inertial mass="0.646926" pos="-0.003141 -0.02872 0.003495" fullinertia="0.007962 0.02811 0.025995 -0.003925 0.010254 0.000704"/>
        <geom fromto="0 0 0 0 -0.316 0"/>
        <body name="link3" pos="0 -0.316 0" quat="1 1 0 0">
          <joint name="joint3" range="-2.8973 2.8973"/>
          <inertial mass="3.228604" pos="0.027518 0.039252 -0.066502" fullinertia="0.037242 0.036155 0.01083 -0.004761 -0.011396 -0.012805"/>
          <geom fromto="0 0 0 0.0825 0 0"/>
          <body name="link4" pos="0.0825 0 0" quat="1 1 0 0">
            <joint name="joint4" range="-3.0718 -0.0698"/>
            <inertial mass="3.587895" pos="-0.05317 0.104419 0.027454" fullinertia="0.025853 0.019552 0.028323 0.007796 -0.001332 0.008641"/>
            <geom fromto="0 0 0 -0.0825 0.384 0"/>
            <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0" childclass="wrist">
              <joint name="joint5" range="-2.8973 2.8973"/>
              <inertial mass="1.225946" pos="-0.011953 0.041065 -0.038437" fullinertia="0.035549 0.029474 0.008627 -0.002117 -0.004037 0.000229"/>
              <geom type="sphere" size="0.045"/>
              <body name="link6" quat="1 1 0 0">
                <joint name="joint6" range="-0.0175 3.7525"/>
                <inertial mass="1.666555" pos="0.060149 -0.014117 -0.010517" fullinertia="0.001964 0.004354 0.005433 0.000109 -0.001158 0.000341"/>
                <geom fromto="0 0 0 0.088 0 0"/>
                <body name="link7" pos="0.088 0 0" quat="1 1 0 0">
                  <joint name="joint7" range="-2.8973 2.8973"/>
                  <inertial mass="0.735522" pos="0.010517 -0.004252 0.061597" fullinertia="0.012516 0.010027 0.004815 -0.000428 -0.001196 -0.000741"/>
                  <geom fromto="0 0 0 0 0 0.107" rgba="0.35 0.55 0.8 1"/>
                  <site name="flange" pos="0 0 0.107" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="joint1" joint="joint1"/>
    <motor name="joint2" joint="joint2"/>
    <motor name="joint3" joint="joint3"/>
    <motor name="joint4" joint="joint4"/>
    <motor name="joint5" joint="joint5" class="wrist"/>
    <motor name="joint6" joint="joint6" class="wrist"/>
    <motor name="joint7" joint="joint7" class="wrist"/>
  </actuator>
</mujoco>
