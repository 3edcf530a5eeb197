<!-- rcap: the bare robot's payload, an empty tool plate (used by data/robots/iiwa7/iiwa7.xml). -->
<mujoco>
  <body name="tool_plate" pos="0 0 0.005">
    <geom name="tool_plate" class="part" type="box" size="0.03 0.03 0.005" mass="0.05"/>
    <site name="tool_tip" pos="0 0 0.005"/>
  </body>
</mujoco>
