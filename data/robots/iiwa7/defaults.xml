<!-- rcap: KUKA LBR iiwa 7 R800, shared compiler/option/default settings.
     Included by every scenario MJCF; see docs/MODEL.md for every number's source. -->
<mujoco>
  <compiler angle="radian" inertiafromgeom="auto"/>
  <!-- 5 ms Euler step (the paper's); elliptic cones and Newton as measured for 0.5 mm clearance.
       The scenario INI's model.timestep_s overrides timestep. -->
  <option timestep="0.005" integrator="Euler" cone="elliptic" solver="Newton"/>
  <custom>
    <!-- Published iiwa 7 R800 joint torque limits, Nm (joints 1..7). -->
    <numeric name="rcap_torque_limits_Nm" data="176 176 110 110 110 40 40"/>
  </custom>
  <default>
    <!-- Robot: no model damping (the impedance controller supplies D), 0.1 kg m^2 armature as the
         rotor-inertia stand-in. Robot geoms collide with fixtures (bit 1) only. -->
    <default class="iiwa">
      <joint type="hinge" limited="true" armature="0.1" damping="0"/>
      <geom type="capsule" contype="4" conaffinity="1" group="1" rgba="0.75 0.75 0.75 1"/>
      <default class="iiwa_orange">
        <geom rgba="1 0.42 0.04 1"/>
      </default>
    </default>
    <!-- Fixtures: static boxes, hard contact tuned for sub-millimetre clearance. -->
    <default class="fixture">
      <geom type="box" contype="1" conaffinity="0" margin="0" solref="0.01 1"
            solimp="0.95 0.99 0.001" friction="1 0.005 0.0001" rgba="0.35 0.45 0.6 1"/>
    </default>
    <!-- Grasped part: priority 1 so the part's friction (the per-particle parameter) decides every
         part-fixture contact; part geoms do not collide with each other or with the robot. -->
    <default class="part">
      <geom contype="2" conaffinity="1" priority="1" margin="0" solref="0.01 1"
            solimp="0.95 0.99 0.001" friction="1 0.005 0.0001" rgba="0.9 0.8 0.2 1"/>
    </default>
  </default>
</mujoco>
