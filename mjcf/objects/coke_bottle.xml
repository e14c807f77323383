<!--
  spamplan object: 0.5 l Coca-Cola PET bottle, full (thesis Sec. 7.4.2, Fig. 7.3b:
  top grasp; its model cloud merges only 5 views).
  An MJCF fragment, not a world (see jug.xml).

  Object frame: origin at the centre of the base on the table, z up.  Units m, kg.
  * height 210 mm, body diameter 66 mm, full mass 0.54 kg (0.5 kg drink + bottle).
  * body cylinder r 33 mm, z 0-140 mm (0.48 kg); shoulder r 24 mm, z 140-175 mm
    (0.04 kg); neck r 13.5 mm, z 175-195 mm; cap r 15 mm, z 195-210 mm (10 g each).
  Geoms in group 2.
-->
<mujoco>
  <worldbody>
    <body name="object">
      <freejoint name="object_free"/>
      <geom name="coke_body" type="cylinder" size="0.033 0.07" pos="0 0 0.07" mass="0.48" group="2" rgba="0.55 0.1 0.1 1"/>
      <geom name="coke_shoulder" type="cylinder" size="0.024 0.0175" pos="0 0 0.1575" mass="0.04" group="2" rgba="0.55 0.1 0.1 1"/>
      <geom name="coke_neck" type="cylinder" size="0.0135 0.01" pos="0 0 0.185" mass="0.01" group="2" rgba="0.8 0.8 0.8 1"/>
      <geom name="coke_cap" type="cylinder" size="0.015 0.0075" pos="0 0 0.2025" mass="0.01" group="2" rgba="0.9 0.1 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
