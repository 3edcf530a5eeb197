<!-- rcap: KUKA LBR iiwa 7 R800 kinematic chain from primitives.
     Body frames are axis-aligned with the base at the zero pose; each body's origin is its joint.
     Joint heights at zero pose 0.1575, 0.3405, 0.5245, 0.74, 0.924, 1.1395, 1.22 m, flange +0.045 m.
     Inertials: published link masses; COM and principal inertias re-expressed in these frames.
     The flange includes "payload.xml", resolved (as every MJCF include) relative to the directory of
     the top-level model file: each scenario directory provides its own grasped part. -->
<mujoco>
  <body name="iiwa_link_0" childclass="iiwa">
    <inertial pos="-0.013 0 0.07" mass="3.863" diaginertia="0.0141 0.0171 0.0178"/>
    <geom name="iiwa_base" type="cylinder" pos="0 0 0.07" size="0.1 0.07"/>
    <body name="iiwa_link_1" pos="0 0 0.1575">
      <inertial pos="0 -0.0347 0.113" mass="2.7025" diaginertia="0.0171 0.0163 0.006"/>
      <joint name="iiwa_joint_1" axis="0 0 1" range="-2.96706 2.96706"/>
      <geom name="iiwa_link_1_geom" fromto="0 0 0.04 0 0 0.15" size="0.065"/>
      <body name="iiwa_link_2" pos="0 0 0.183">
        <inertial pos="0 0.0344 0.0668" mass="2.7258" diaginertia="0.017 0.0061 0.0162"/>
        <joint name="iiwa_joint_2" axis="0 1 0" range="-2.0944 2.0944"/>
        <geom name="iiwa_link_2_geom" class="iiwa_orange" fromto="0 0 0.04 0 0 0.15" size="0.065"/>
        <body name="iiwa_link_3" pos="0 0 0.184">
          <inertial pos="0 0.0296 0.1265" mass="3.175" diaginertia="0.025 0.0238 0.0076"/>
          <joint name="iiwa_joint_3" axis="0 0 1" range="-2.96706 2.96706"/>
          <geom name="iiwa_link_3_geom" fromto="0 0 0.04 0 0 0.18" size="0.06"/>
          <body name="iiwa_link_4" pos="0 0 0.2155">
            <inertial pos="0 -0.034 0.067" mass="2.73" diaginertia="0.017 0.0061 0.0162"/>
            <joint name="iiwa_joint_4" axis="0 -1 0" range="-2.0944 2.0944"/>
            <geom name="iiwa_link_4_geom" class="iiwa_orange" fromto="0 0 0.04 0 0 0.15" size="0.06"/>
            <body name="iiwa_link_5" pos="0 0 0.184">
              <inertial pos="-0.0001 -0.021 0.076" mass="1.69" diaginertia="0.01 0.0087 0.00449"/>
              <joint name="iiwa_joint_5" axis="0 0 1" range="-2.96706 2.96706"/>
              <geom name="iiwa_link_5_geom" fromto="0 0 0.04 0 0 0.17" size="0.055"/>
              <body name="iiwa_link_6" pos="0 0 0.2155">
                <inertial pos="0 0.0005 0.0026" mass="1.8" diaginertia="0.0051 0.0035 0.0049"/>
                <joint name="iiwa_joint_6" axis="0 1 0" range="-2.0944 2.0944"/>
                <geom name="iiwa_link_6_geom" class="iiwa_orange" fromto="0 0 -0.01 0 0 0.01" size="0.055"/>
                <body name="iiwa_link_7" pos="0 0 0.0805">
                  <inertial pos="0 0 0.0294" mass="0.4" diaginertia="0.0004 0.0004 0.0005"/>
                  <joint name="iiwa_joint_7" axis="0 0 1" range="-3.05433 3.05433"/>
                  <geom name="iiwa_link_7_geom" fromto="0 0 0.01 0 0 0.025" size="0.04"/>
                  <body name="iiwa_flange" pos="0 0 0.045">
                    <site name="iiwa_flange" size="0.005"/>
                    <include file="payload.xml"/>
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
