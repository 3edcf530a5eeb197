<!-- rcap PEG benchmark: KUKA iiwa 7 holding a 20 mm square peg above a square hole.
     Clearance = hole width - peg width = 20.5 mm - 20.0 mm = 0.5 mm (0.25 mm per side when centred).
     The hole is 30 mm deep, built from four 20 mm thick wall boxes and a bottom plate; the fixture's
     top surface is 20 mm below the peg tip at the start pose. Geometry in docs/SCENARIOS.md. -->
<mujoco model="rcap-peg">
  <include file="../../robots/iiwa7/defaults.xml"/>
  <size njmax="100" nconmax="40" nstack="20000"/>
  <worldbody>
    <include file="../../robots/iiwa7/arm.xml"/>
    <!-- Hole axis at x = 0.536382, y = 0; top surface at z = 0.263908. Half width 10.25 mm. -->
    <body name="fixture" pos="0.536382 0 0.263908">
      <geom name="wall_px" class="fixture" pos=" 0.02025 0 -0.015" size="0.01 0.03025 0.015"/>
      <geom name="wall_nx" class="fixture" pos="-0.02025 0 -0.015" size="0.01 0.03025 0.015"/>
      <geom name="wall_py" class="fixture" pos="0  0.02025 -0.015" size="0.01025 0.01 0.015"/>
      <geom name="wall_ny" class="fixture" pos="0 -0.02025 -0.015" size="0.01025 0.01 0.015"/>
      <geom name="bottom" class="fixture" pos="0 0 -0.035" size="0.03025 0.03025 0.005"/>
      <!-- Goal: the tip 20 mm inside the hole (+z out of the hole). -->
      <site name="hole_goal" pos="0 0 -0.02" size="0.002"/>
      <site name="hole_top" pos="0 0 0" size="0.002"/>
    </body>
  </worldbody>
</mujoco>
