<!-- rcap PEG: the grasped part, a 20 x 20 x 80 mm square peg rigidly held at the flange.
     Its body frame is the grasp frame: the per-particle grasp offset shifts body_pos in x and y. -->
<mujoco>
  <body name="peg" pos="0 0 0.04">
    <geom name="peg" class="part" type="box" size="0.01 0.01 0.04" mass="0.1"/>
    <site name="peg_tip" pos="0 0 0.04" size="0.002"/>
  </body>
</mujoco>
