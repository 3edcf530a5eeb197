<!-- rcap: the bare KUKA LBR iiwa 7 R800 (no fixture), e.g. for `mujoco-testspeed`. -->
<mujoco model="iiwa7">
  <include file="defaults.xml"/>
  <size njmax="50" nconmax="20" nstack="20000"/>
  <worldbody>
    <include file="arm.xml"/>
  </worldbody>
</mujoco>
