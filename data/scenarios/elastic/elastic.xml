<!-- rcap ELASTIC benchmark: KUKA iiwa 7 holding a wire-like part (eight capsules joined by 2-DoF
     joints, the paper's eq. 7) above a round hole. Wire diameter 6 mm, hole diameter 8 mm: 2 mm
     diametral clearance (1 mm per side when centred). The hole is an octagon of eight 10 mm thick wall
     boxes (inscribed radius 4 mm) and a bottom plate, 30 mm deep; its axis and top surface are where
     PEG's are, so the same start pose holds the wire tip 20 mm above the hole. docs/SCENARIOS.md. -->
<mujoco model="rcap-elastic">
  <include file="../../robots/iiwa7/defaults.xml"/>
  <size njmax="150" nconmax="50" nstack="40000"/>
  <worldbody>
    <include file="../../robots/iiwa7/arm.xml"/>
    <body name="fixture" pos="0.536382 0 0.263908">
      <geom name="wall_0" class="fixture" pos="0.009000 0.000000 -0.015" size="0.0050 0.005799 0.015" euler="0 0 0.000000"/>
      <geom name="wall_1" class="fixture" pos="0.006364 0.006364 -0.015" size="0.0050 0.005799 0.015" euler="0 0 0.785398"/>
      <geom name="wall_2" class="fixture" pos="0.000000 0.009000 -0.015" size="0.0050 0.005799 0.015" euler="0 0 1.570796"/>
      <geom name="wall_3" class="fixture" pos="-0.006364 0.006364 -0.015" size="0.0050 0.005799 0.015" euler="0 0 2.356194"/>
      <geom name="wall_4" class="fixture" pos="-0.009000 0.000000 -0.015" size="0.0050 0.005799 0.015" euler="0 0 3.141593"/>
      <geom name="wall_5" class="fixture" pos="-0.006364 -0.006364 -0.015" size="0.0050 0.005799 0.015" euler="0 0 3.926991"/>
      <geom name="wall_6" class="fixture" pos="-0.000000 -0.009000 -0.015" size="0.0050 0.005799 0.015" euler="0 0 4.712389"/>
      <geom name="wall_7" class="fixture" pos="0.006364 -0.006364 -0.015" size="0.0050 0.005799 0.015" euler="0 0 5.497787"/>
      <geom name="bottom" class="fixture" pos="0 0 -0.035" size="0.016 0.016 0.005"/>
      <!-- Goal: the wire tip 20 mm inside the hole (+z out of the hole). -->
      <site name="hole_goal" pos="0 0 -0.02" size="0.002"/>
      <site name="hole_top" pos="0 0 0" size="0.002"/>
    </body>
  </worldbody>
</mujoco>
