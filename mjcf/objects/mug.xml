<!--
  spamplan object: a ceramic mug with a handle (a new object for issue 15:
  hollow, with a handle; its grasp comes from `spamplan object grasp`).
  An MJCF fragment, not a world (see jug.xml).

  Object frame: origin at the centre of the base on the table, z up, the
  handle on +x.  Units m, kg.
  * 300 ml mug class: outer diameter 82 mm, height 95 mm, wall 5 mm, 0.32 kg
    (12 walls x 20 g + base 40 g + handle 40 g).
  * walls: 12 boxes 30 deg apart at radius 38.5 mm from z = 8 mm to the rim at
    95 mm; base: cylinder r 41 mm, 8 mm thick.
  * handle: three capsules r 6 mm, a loop 30 mm out from the wall on +x,
    between z = 25 and 75 mm.
  Geoms in group 2.
-->
<mujoco>
  <worldbody>
    <body name="object">
      <freejoint name="object_free"/>
      <geom name="mug_base" type="cylinder" size="0.041 0.004" pos="0 0 0.004" mass="0.04" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall00" type="box" size="0.0025 0.0108 0.0435" pos="0.03850 0.00000 0.0515" euler="0 0 0.00000" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall01" type="box" size="0.0025 0.0108 0.0435" pos="0.03334 0.01925 0.0515" euler="0 0 0.52360" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall02" type="box" size="0.0025 0.0108 0.0435" pos="0.01925 0.03334 0.0515" euler="0 0 1.04720" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall03" type="box" size="0.0025 0.0108 0.0435" pos="0.00000 0.03850 0.0515" euler="0 0 1.57080" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall04" type="box" size="0.0025 0.0108 0.0435" pos="-0.01925 0.03334 0.0515" euler="0 0 2.09440" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall05" type="box" size="0.0025 0.0108 0.0435" pos="-0.03334 0.01925 0.0515" euler="0 0 2.61799" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall06" type="box" size="0.0025 0.0108 0.0435" pos="-0.03850 0.00000 0.0515" euler="0 0 3.14159" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall07" type="box" size="0.0025 0.0108 0.0435" pos="-0.03334 -0.01925 0.0515" euler="0 0 3.66519" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall08" type="box" size="0.0025 0.0108 0.0435" pos="-0.01925 -0.03334 0.0515" euler="0 0 4.18879" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall09" type="box" size="0.0025 0.0108 0.0435" pos="-0.00000 -0.03850 0.0515" euler="0 0 4.71239" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall10" type="box" size="0.0025 0.0108 0.0435" pos="0.01925 -0.03334 0.0515" euler="0 0 5.23599" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_wall11" type="box" size="0.0025 0.0108 0.0435" pos="0.03334 -0.01925 0.0515" euler="0 0 5.75959" mass="0.0200" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_handle_top" type="capsule" size="0.006" fromto="0.040 0 0.075 0.071 0 0.075" mass="0.012" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_handle_side" type="capsule" size="0.006" fromto="0.071 0 0.075 0.071 0 0.025" mass="0.016" group="2" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_handle_bottom" type="capsule" size="0.006" fromto="0.071 0 0.025 0.040 0 0.025" mass="0.012" group="2" rgba="0.9 0.9 0.85 1"/>
    </body>
  </worldbody>
</mujoco>
