<!-- The paper's two-link arm (Fig. 7) for MuJoCo, from notes/control-theory.md §4: angles from +x, q2
     relative to link 1, gravity along -y, inertia about each centre of mass (only Izz matters for a z hinge).
     RK4 at 1 ms, so ten mj_step calls make one 100 Hz sample with the torque held. -->
<mujoco model="two_link_planar_arm">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 -9.81 0">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="q1" type="hinge" axis="0 0 1" damping="0" armature="0"/>
      <inertial pos="0.5 0 0" mass="20" diaginertia="0.8 0.8 0.8"/>
      <geom type="capsule" fromto="0 0 0 1 0 0" size="0.03" contype="0" conaffinity="0"/>
      <body name="link2" pos="1 0 0">
        <joint name="q2" type="hinge" axis="0 0 1" damping="0" armature="0"/>
        <inertial pos="0.5 0 0" mass="10" diaginertia="0.2 0.2 0.2"/>
        <geom type="capsule" fromto="0 0 0 1 0 0" size="0.03" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="q1" gear="1"/>
    <motor name="tau2" joint="q2" gear="1"/>
  </actuator>
</mujoco>
