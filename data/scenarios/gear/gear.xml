<!-- rcap GEAR benchmark (after the Siemens robot-learning challenge): KUKA iiwa 7 holding a gear with
     a 21 mm square opening above a fixed 20 mm square shaft. Clearance = opening width - shaft width
     = 21 mm - 20 mm = 1 mm (0.5 mm per side when centred). The shaft is a 20 x 20 mm box standing
     20 mm above an 80 x 80 x 10 mm base plate (the seat). No chamfers. The shaft's axis and top face are
     where PEG's hole axis and top surface are, so the same start pose holds the gear's bottom face
     20 mm above the shaft top. Goal: the gear's bottom face 15 mm down the shaft (it rests on the base
     plate at 20 mm). Geometry in docs/SCENARIOS.md. -->
<mujoco model="rcap-gear">
  <include file="../../robots/iiwa7/defaults.xml"/>
  <size njmax="400" nconmax="100" nstack="40000"/>
  <worldbody>
    <include file="../../robots/iiwa7/arm.xml"/>
    <!-- Shaft axis at x = 0.536382, y = 0; shaft top at z = 0.263908. Shaft half width 10 mm. -->
    <body name="fixture" pos="0.536382 0 0.263908">
      <geom name="shaft" class="fixture" pos="0 0 -0.015" size="0.01 0.01 0.015"/>
      <!-- Base plate: top face 20 mm below the shaft top. -->
      <geom name="base" class="fixture" pos="0 0 -0.025" size="0.04 0.04 0.005"/>
      <!-- Goal: the gear's bottom face 15 mm down the shaft (+z up the shaft). -->
      <site name="gear_goal" pos="0 0 -0.015" size="0.002"/>
      <site name="shaft_top" pos="0 0 0" size="0.002"/>
      <site name="base_top" pos="0 0 -0.02" size="0.002"/>
    </body>
  </worldbody>
</mujoco>
