<!--
  spamplan object: plastic jug with a handle and an open top (thesis Sec. 7.4.2,
  Fig. 7.3a: the rim grasp puts the thumb inside the convex hull).
  An MJCF fragment, not a world: GraspWorld::compose includes it next to
  mjcf/grasp/robot.xml (or table.xml).

  Object frame: origin at the centre of the base on the table, z up, the handle
  on +x.  Units m, kg.
  * 1.5 l household plastic jug class: outer diameter 126 mm, height 170 mm,
    wall 3 mm, empty mass 0.25 kg (12 walls x 15 g + base 40 g + handle 30 g).
  * walls: 12 boxes (30 deg apart, 33.6 mm wide so neighbours overlap) at radius
    61.5 mm from z = 6 mm to the rim at z = 170 mm; hollow, so rays and fingers
    reach the inside.  They start above the base so only the base touches the
    table (few contacts, nconmax stays small).
  * base: cylinder r 62 mm, 6 mm thick (plane-cylinder contacts are multi-point).
  * handle: three capsules r 8 mm, a loop 40 mm out from the wall on +x,
    between z = 50 and 150 mm.
  Geoms in group 2 (objects), default contype/conaffinity (collide with table
  and robot).
-->
<mujoco>
  <worldbody>
    <body name="object">
      <freejoint name="object_free"/>
      <geom name="jug_base" type="cylinder" size="0.062 0.003" pos="0 0 0.003" mass="0.04" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall00" type="box" size="0.0015 0.0168 0.082" pos="0.06150 0.00000 0.088" euler="0 0 0.00000" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall01" type="box" size="0.0015 0.0168 0.082" pos="0.05326 0.03075 0.088" euler="0 0 0.52360" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall02" type="box" size="0.0015 0.0168 0.082" pos="0.03075 0.05326 0.088" euler="0 0 1.04720" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall03" type="box" size="0.0015 0.0168 0.082" pos="0.00000 0.06150 0.088" euler="0 0 1.57080" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall04" type="box" size="0.0015 0.0168 0.082" pos="-0.03075 0.05326 0.088" euler="0 0 2.09440" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall05" type="box" size="0.0015 0.0168 0.082" pos="-0.05326 0.03075 0.088" euler="0 0 2.61799" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall06" type="box" size="0.0015 0.0168 0.082" pos="-0.06150 0.00000 0.088" euler="0 0 3.14159" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall07" type="box" size="0.0015 0.0168 0.082" pos="-0.05326 -0.03075 0.088" euler="0 0 3.66519" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall08" type="box" size="0.0015 0.0168 0.082" pos="-0.03075 -0.05326 0.088" euler="0 0 4.18879" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall09" type="box" size="0.0015 0.0168 0.082" pos="-0.00000 -0.06150 0.088" euler="0 0 4.71239" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall10" type="box" size="0.0015 0.0168 0.082" pos="0.03075 -0.05326 0.088" euler="0 0 5.23599" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_wall11" type="box" size="0.0015 0.0168 0.082" pos="0.05326 -0.03075 0.088" euler="0 0 5.75959" mass="0.015" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_handle_top" type="capsule" fromto="0.062 0 0.15 0.102 0 0.15" size="0.008" mass="0.008" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_handle_grip" type="capsule" fromto="0.102 0 0.15 0.102 0 0.05" size="0.008" mass="0.014" group="2" rgba="0.85 0.85 0.95 1"/>
      <geom name="jug_handle_bottom" type="capsule" fromto="0.102 0 0.05 0.062 0 0.05" size="0.008" mass="0.008" group="2" rgba="0.85 0.85 0.95 1"/>
    </body>
  </worldbody>
</mujoco>
