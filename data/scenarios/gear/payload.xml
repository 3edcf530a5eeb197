<!-- rcap GEAR: the grasped part, a gear held by a two-finger gripper at the flange.
     The gear is a 48 x 48 x 10 mm plate with a 21 x 21 mm square opening through its centre, built from
     four boxes (two 48 x 13.5 mm, two 13.5 x 21 mm), plus twelve 6 x 6 x 6 mm box teeth on the rim
     (three per side, 14 mm apart) that make it 60 mm across; the teeth are centred in the plate's
     thickness, 2 mm short of both faces, so only the plate touches a flat seat. The gripper is a
     50 x 16 x 15 mm palm at the flange and two 6 x 16 x 55 mm fingers at x = +-18.5 mm, on the plate
     beside the opening: a shaft can stand up through the opening 45 mm past the gear's top face.
     The gear's bottom face is 80 mm below the flange (as PEG's tip); its centre is the tip site.
     The body frame is the grasp frame: the per-particle grasp offset shifts body_pos in x and y.
     Mass 0.132 kg (plate 0.08, teeth 0.012, gripper 0.04). -->
<mujoco>
  <body name="gear" pos="0 0 0.075">
    <!-- Plate: z = -5 .. +5 mm around the body origin (+z toward the gear's bottom face). -->
    <geom name="plate_py" class="part" type="box" pos="0  0.01725 0" size="0.024 0.00675 0.005" mass="0.02"/>
    <geom name="plate_ny" class="part" type="box" pos="0 -0.01725 0" size="0.024 0.00675 0.005" mass="0.02"/>
    <geom name="plate_px" class="part" type="box" pos=" 0.01725 0 0" size="0.00675 0.0105 0.005" mass="0.02"/>
    <geom name="plate_nx" class="part" type="box" pos="-0.01725 0 0" size="0.00675 0.0105 0.005" mass="0.02"/>
    <!-- Teeth: 24 .. 30 mm from the centre. -->
    <geom name="tooth_px_0" class="part" type="box" pos=" 0.027 -0.014 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_px_1" class="part" type="box" pos=" 0.027  0     0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_px_2" class="part" type="box" pos=" 0.027  0.014 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_nx_0" class="part" type="box" pos="-0.027 -0.014 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_nx_1" class="part" type="box" pos="-0.027  0     0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_nx_2" class="part" type="box" pos="-0.027  0.014 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_py_0" class="part" type="box" pos="-0.014  0.027 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_py_1" class="part" type="box" pos=" 0      0.027 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_py_2" class="part" type="box" pos=" 0.014  0.027 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_ny_0" class="part" type="box" pos="-0.014 -0.027 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_ny_1" class="part" type="box" pos=" 0     -0.027 0" size="0.003 0.003 0.003" mass="0.001"/>
    <geom name="tooth_ny_2" class="part" type="box" pos=" 0.014 -0.027 0" size="0.003 0.003 0.003" mass="0.001"/>
    <!-- Gripper: palm at flange z 0 .. 15 mm, fingers from 15 mm down to the plate's top face (70 mm). -->
    <geom name="palm" class="part" type="box" pos="0 0 -0.0675" size="0.025 0.008 0.0075" mass="0.02"/>
    <geom name="finger_px" class="part" type="box" pos=" 0.0185 0 -0.0325" size="0.003 0.008 0.0275" mass="0.01"/>
    <geom name="finger_nx" class="part" type="box" pos="-0.0185 0 -0.0325" size="0.003 0.008 0.0275" mass="0.01"/>
    <site name="gear_tip" pos="0 0 0.005" size="0.002"/>
  </body>
</mujoco>
