<!-- rcap PUZZLE: the grasped part, a T-shaped key rigidly held at the flange: a 20 x 20 x 10 mm clamp
     at the flange, an 8 x 8 x 62 mm neck, and a 14 x 14 x 8 mm foot whose bottom face is 80 mm below
     the flange (as PEG's tip); the foot's bottom centre is the tip site. The foot is wider than the
     fixture's 10 mm slit, so it can only travel under the overhang once it is in the channel; the neck
     is long enough to stand through the slit with the foot at the bottom of the final hole.
     The body frame is the grasp frame: the per-particle grasp offset shifts body_pos in x and y.
     Mass 0.1 kg (clamp 0.02, neck 0.03, foot 0.05). -->
<mujoco>
  <body name="key" pos="0 0 0.04">
    <geom name="clamp" class="part" type="box" pos="0 0 -0.035" size="0.01 0.01 0.005" mass="0.02"/>
    <geom name="neck" class="part" type="box" pos="0 0 0.001" size="0.004 0.004 0.031" mass="0.03"/>
    <geom name="foot" class="part" type="box" pos="0 0 0.036" size="0.007 0.007 0.004" mass="0.05"/>
    <site name="key_tip" pos="0 0 0.04" size="0.002"/>
  </body>
</mujoco>
