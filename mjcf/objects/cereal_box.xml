<!--
  spamplan object: a cereal box (a new object for issue 15: 180 mm along y,
  wider than the hand opens, so it can only be taken across its 60 mm
  thickness; its grasp comes from `spamplan object grasp`).
  An MJCF fragment, not a world (see jug.xml).

  Object frame: origin at the centre of the base on the table, z up.  Units m, kg.
  * a 375 g cereal box class: 60 x 180 x 200 mm, 0.4 kg, one box geom.
  Geoms in group 2.
-->
<mujoco>
  <worldbody>
    <body name="object">
      <freejoint name="object_free"/>
      <geom name="cereal_box" type="box" size="0.03 0.09 0.10" pos="0 0 0.10" mass="0.4" group="2" rgba="0.9 0.7 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
