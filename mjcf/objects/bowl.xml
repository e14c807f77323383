<!--
  spamplan object: a wide, low bowl (a new object for issue 15: wider than
  the hand opens; its grasp comes from `spamplan object grasp`).
  An MJCF fragment, not a world (see jug.xml).

  Object frame: origin at the centre of the base on the table, z up.  Units m, kg.
  * cereal bowl class: outer diameter 160 mm, height 60 mm, wall 5 mm,
    0.3 kg (12 walls x 20 g + base 60 g).
  * walls: 12 vertical boxes 30 deg apart at radius 77.5 mm from z = 6 mm
    to the rim at 60 mm; base: cylinder r 80 mm, 6 mm thick.
  Geoms in group 2.
-->
<mujoco>
  <worldbody>
    <body name="object">
      <freejoint name="object_free"/>
      <geom name="bowl_base" type="cylinder" size="0.080 0.003" pos="0 0 0.003" mass="0.06" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall00" type="box" size="0.0025 0.0217 0.0270" pos="0.07750 0.00000 0.0330" euler="0 0 0.00000" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall01" type="box" size="0.0025 0.0217 0.0270" pos="0.06712 0.03875 0.0330" euler="0 0 0.52360" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall02" type="box" size="0.0025 0.0217 0.0270" pos="0.03875 0.06712 0.0330" euler="0 0 1.04720" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall03" type="box" size="0.0025 0.0217 0.0270" pos="0.00000 0.07750 0.0330" euler="0 0 1.57080" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall04" type="box" size="0.0025 0.0217 0.0270" pos="-0.03875 0.06712 0.0330" euler="0 0 2.09440" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall05" type="box" size="0.0025 0.0217 0.0270" pos="-0.06712 0.03875 0.0330" euler="0 0 2.61799" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall06" type="box" size="0.0025 0.0217 0.0270" pos="-0.07750 0.00000 0.0330" euler="0 0 3.14159" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall07" type="box" size="0.0025 0.0217 0.0270" pos="-0.06712 -0.03875 0.0330" euler="0 0 3.66519" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall08" type="box" size="0.0025 0.0217 0.0270" pos="-0.03875 -0.06712 0.0330" euler="0 0 4.18879" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall09" type="box" size="0.0025 0.0217 0.0270" pos="-0.00000 -0.07750 0.0330" euler="0 0 4.71239" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall10" type="box" size="0.0025 0.0217 0.0270" pos="0.03875 -0.06712 0.0330" euler="0 0 5.23599" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
      <geom name="bowl_wall11" type="box" size="0.0025 0.0217 0.0270" pos="0.06712 -0.03875 0.0330" euler="0 0 5.75959" mass="0.0200" group="2" rgba="0.3 0.5 0.8 1"/>
    </body>
  </worldbody>
</mujoco>
