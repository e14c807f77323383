<!--
  spamplan object: desktop stapler (thesis Sec. 7.4.2, Fig. 7.3c: rim grasp).
  An MJCF fragment, not a world (see jug.xml).

  Object frame: origin under the middle of the base on the table, x along the
  stapler (hinge at -x), z up.  Units m, kg.
  * full-strip office stapler: 180 x 40 mm footprint, 57.5 mm tall, 0.35 kg.
  * base box 180 x 40 x 15 mm (0.2 kg); top arm 170 x 35 x 25 mm at z 32.5-57.5 mm,
    5 mm forward of the base centre (0.12 kg); hinge block 30 x 35 x 18 mm at the
    back joining them (0.03 kg).
  Geoms in group 2.
-->
<mujoco>
  <worldbody>
    <body name="object">
      <freejoint name="object_free"/>
      <geom name="stapler_base" type="box" size="0.09 0.02 0.0075" pos="0 0 0.0075" mass="0.2" group="2" rgba="0.15 0.15 0.15 1"/>
      <geom name="stapler_hinge" type="box" size="0.015 0.0175 0.009" pos="-0.07 0 0.024" mass="0.03" group="2" rgba="0.15 0.15 0.15 1"/>
      <geom name="stapler_arm" type="box" size="0.085 0.0175 0.0125" pos="0.005 0 0.045" mass="0.12" group="2" rgba="0.1 0.2 0.6 1"/>
    </body>
  </worldbody>
</mujoco>
