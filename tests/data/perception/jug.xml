<!-- Perception test scene: a table and a jug-like object (closed cylinder body
     with a box-wall handle on its +x side). Object frame = bottom centre.
     The handle stays below z = 0.11 so a camera at <= 40° elevation on the -x
     side cannot see it (the "symmetric-ish" view). -->
<mujoco model="perception_jug">
  <compiler angle="degree" autolimits="true"/>
  <size nconmax="40" njmax="150"/>
  <worldbody>
    <geom name="table" type="box" pos="0 0 0.2" size="0.5 0.5 0.2" group="0"/>
    <body name="object" pos="0 0 0.4">
      <freejoint name="object_free"/>
      <geom name="jug_body" type="cylinder" pos="0 0 0.075" size="0.05 0.075" group="2" mass="0.3"/>
      <geom name="handle_low" type="box" pos="0.068 0 0.035" size="0.02 0.008 0.008" group="2" mass="0.01"/>
      <geom name="handle_high" type="box" pos="0.068 0 0.1" size="0.02 0.008 0.008" group="2" mass="0.01"/>
      <geom name="handle_bar" type="box" pos="0.08 0 0.0675" size="0.008 0.008 0.0405" group="2" mass="0.01"/>
    </body>
  </worldbody>
</mujoco>
