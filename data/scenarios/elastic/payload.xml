<!-- rcap ELASTIC: the grasped part, a wire of eight 9 mm capsule segments (radius 3 mm, 2 g each)
     hanging from an 8 mm clamp at the flange, ending in a 3.5 x 3.5 x 2 mm square nose (its flat end
     spreads a push over four contacts; the last capsule's round end above it acts as a chamfer); the tip is 80 mm from the flange, as PEG's. Joint i (two
     hinges about x and y at the segment's top end) joins segment i to the clamp (i = 1) or to segment
     i - 1: 8 joints, 16 DoF. Stiffness and damping are the per-particle parameters (jnt_stiffness and
     dof_damping, written by rcap); the values here are the nominal ones. The clamp's body frame is
     the grasp frame: the grasp offset shifts its body_pos in x and y. Part geoms (class part) do not
     collide with each other. Every hinge has an armature of 0.003 kg m^2, set explicitly (the arm's
     childclass would give it the arm's 0.1 rotor stand-in): it gives the 2 g segments enough effective
     mass for the soft contacts to hold the clearance and keeps the explicit springs stable at 5 ms
     (docs/SCENARIOS.md, ELASTIC). -->
<mujoco>
  <body name="wire" pos="0 0 0">
    <geom name="clamp" class="part" type="box" pos="0 0 0.004" size="0.006 0.006 0.004" mass="0.01"/>
    <body name="wire_1" pos="0 0 0.008">
      <joint name="wire_1_x" type="hinge" axis="1 0 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
      <joint name="wire_1_y" type="hinge" axis="0 1 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
      <geom name="wire_1" class="part" type="capsule" fromto="0 0 0.003 0 0 0.006" size="0.003" mass="0.002"/>
      <body name="wire_2" pos="0 0 0.009">
        <joint name="wire_2_x" type="hinge" axis="1 0 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
        <joint name="wire_2_y" type="hinge" axis="0 1 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
        <geom name="wire_2" class="part" type="capsule" fromto="0 0 0.003 0 0 0.006" size="0.003" mass="0.002"/>
        <body name="wire_3" pos="0 0 0.009">
          <joint name="wire_3_x" type="hinge" axis="1 0 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
          <joint name="wire_3_y" type="hinge" axis="0 1 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
          <geom name="wire_3" class="part" type="capsule" fromto="0 0 0.003 0 0 0.006" size="0.003" mass="0.002"/>
          <body name="wire_4" pos="0 0 0.009">
            <joint name="wire_4_x" type="hinge" axis="1 0 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
            <joint name="wire_4_y" type="hinge" axis="0 1 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
            <geom name="wire_4" class="part" type="capsule" fromto="0 0 0.003 0 0 0.006" size="0.003" mass="0.002"/>
            <body name="wire_5" pos="0 0 0.009">
              <joint name="wire_5_x" type="hinge" axis="1 0 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
              <joint name="wire_5_y" type="hinge" axis="0 1 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
              <geom name="wire_5" class="part" type="capsule" fromto="0 0 0.003 0 0 0.006" size="0.003" mass="0.002"/>
              <body name="wire_6" pos="0 0 0.009">
                <joint name="wire_6_x" type="hinge" axis="1 0 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
                <joint name="wire_6_y" type="hinge" axis="0 1 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
                <geom name="wire_6" class="part" type="capsule" fromto="0 0 0.003 0 0 0.006" size="0.003" mass="0.002"/>
                <body name="wire_7" pos="0 0 0.009">
                  <joint name="wire_7_x" type="hinge" axis="1 0 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
                  <joint name="wire_7_y" type="hinge" axis="0 1 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
                  <geom name="wire_7" class="part" type="capsule" fromto="0 0 0.003 0 0 0.006" size="0.003" mass="0.002"/>
                  <body name="wire_8" pos="0 0 0.009">
                    <joint name="wire_8_x" type="hinge" axis="1 0 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
                    <joint name="wire_8_y" type="hinge" axis="0 1 0" limited="false" armature="0.003" stiffness="1" damping="0.25"/>
                    <geom name="wire_8" class="part" type="capsule" fromto="0 0 0.003 0 0 0.004" size="0.003" mass="0.0015"/>
                  <geom name="nose" class="part" type="box" pos="0 0 0.008" size="0.00175 0.00175 0.001" mass="0.0005"/>
                    <site name="wire_tip" pos="0 0 0.009" size="0.002"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
