<!-- Perception test scene: a table, a box object (10 x 8 x 6 cm, centre at
     z = 0.43) and a static occluder plate on the -y side of the object. -->
<mujoco model="perception_box">
  <compiler angle="degree" autolimits="true"/>
  <size nconmax="40" njmax="150"/>
  <worldbody>
    <geom name="table" type="box" pos="0 0 0.2" size="0.5 0.5 0.2" group="0"/>
    <geom name="occluder" type="box" pos="0 -0.25 0.43" size="0.02 0.005 0.015" group="0"/>
    <body name="object" pos="0 0 0.4">
      <freejoint name="object_free"/>
      <geom name="box" type="box" pos="0 0 0.03" size="0.05 0.04 0.03" group="2" mass="0.2"/>
    </body>
  </worldbody>
</mujoco>
