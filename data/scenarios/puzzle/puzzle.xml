<!-- rcap PUZZLE benchmark (after Dakin et al., as in B-EST): KUKA iiwa 7 holding a T-shaped key (an
     8 mm square neck on a 14 x 14 x 8 mm foot) above a fixture that takes three consecutive joins:
       (1) insert the foot down through a 16 x 16 mm entry opening A in a 6 mm top plate into a channel
           (2 mm clearance);
       (2) slide it 30 mm along +y in the channel (16 mm wide, 10 mm high: 2 mm lateral and vertical
           clearance) under the top plate, the neck running in a 10 mm slit (2 mm clearance);
       (3) drop it down a 15 x 15 mm, 10 mm deep hole B in the channel floor (1 mm clearance), whose far
           wall is flush with the channel's end wall and whose -x wall is flush with the channel's.
     Fixture frame (world axes): A's centre on the top surface is the origin, at PEG's hole axis and
     top surface, so the start pose holds the foot 20 mm above A. Layers: top plate z -6..0 mm,
     channel -16..-6, floor with hole B (centre y = 30 mm) -26..-16, bottom plate -31..-26. The outer
     block spans x -20..20, y -20..50 mm; its 15 boxes are listed per layer below. The slit (x +-5 mm,
     y 8..35) is narrower than the foot, so B cannot be reached from above: the final pose needs all
     three joins. Goal: the foot's bottom face at the bottom of B. Geometry in docs/SCENARIOS.md. -->
<mujoco model="rcap-puzzle">
  <include file="../../robots/iiwa7/defaults.xml"/>
  <size njmax="300" nconmax="60" nstack="30000"/>
  <worldbody>
    <include file="../../robots/iiwa7/arm.xml"/>
    <body name="fixture" pos="0.536382 0 0.263908">
      <!-- Top plate (the overhang): entry A x,y in [-8, 8] mm, slit x in [-5, 5], y in [8, 35]. -->
      <geom name="top_front" class="fixture" pos="0 -0.014 -0.003" size="0.02 0.006 0.003"/>
      <geom name="top_entry_px" class="fixture" pos="0.014 0 -0.003" size="0.006 0.008 0.003"/>
      <geom name="top_entry_nx" class="fixture" pos="-0.014 0 -0.003" size="0.006 0.008 0.003"/>
      <geom name="top_slit_px" class="fixture" pos="0.0125 0.0215 -0.003" size="0.0075 0.0135 0.003"/>
      <geom name="top_slit_nx" class="fixture" pos="-0.0125 0.0215 -0.003" size="0.0075 0.0135 0.003"/>
      <geom name="top_back" class="fixture" pos="0 0.0425 -0.003" size="0.02 0.0075 0.003"/>
      <!-- Channel walls: channel x in [-8, 8] mm, y in [-8, 37.5]. -->
      <geom name="channel_px" class="fixture" pos="0.014 0.015 -0.011" size="0.006 0.035 0.005"/>
      <geom name="channel_nx" class="fixture" pos="-0.014 0.015 -0.011" size="0.006 0.035 0.005"/>
      <geom name="channel_front" class="fixture" pos="0 -0.014 -0.011" size="0.008 0.006 0.005"/>
      <geom name="channel_end" class="fixture" pos="0 0.04375 -0.011" size="0.008 0.00625 0.005"/>
      <!-- Floor with hole B: x in [-8, 7] mm, y in [22.5, 37.5]: flush with the channel's -x side wall
           and its end wall, so a foot pushed into that corner of the channel is over B whatever its
           grasp offset (a funnel; the other two sides leave 1 mm). -->
      <geom name="floor_front" class="fixture" pos="0 0.00125 -0.021" size="0.02 0.02125 0.005"/>
      <geom name="floor_back" class="fixture" pos="0 0.04375 -0.021" size="0.02 0.00625 0.005"/>
      <geom name="floor_px" class="fixture" pos="0.0135 0.03 -0.021" size="0.0065 0.0075 0.005"/>
      <geom name="floor_nx" class="fixture" pos="-0.014 0.03 -0.021" size="0.006 0.0075 0.005"/>
      <geom name="bottom" class="fixture" pos="0 0.015 -0.0285" size="0.02 0.035 0.0025"/>
      <!-- Goal: the foot's bottom face at the bottom of hole B (+z up). -->
      <site name="puzzle_goal" pos="-0.0005 0.03 -0.026" size="0.002"/>
      <site name="entry_top" pos="0 0 0" size="0.002"/>
      <site name="channel_a" pos="0 0 -0.016" size="0.002"/>
      <site name="channel_b" pos="0 0.03 -0.016" size="0.002"/>
    </body>
  </worldbody>
</mujoco>
