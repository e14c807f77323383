<!--
  spamplan object: Mr Muscle style trigger spray bottle, full (thesis Sec. 7.4.2,
  Fig. 7.3d: rim grasp).  An MJCF fragment, not a world (see jug.xml).

  Object frame: origin at the centre of the base on the table, nozzle on +x, z up.
  Units m, kg.
  * 500 ml class: body 90 x 60 x 190 mm, trigger head on top to 260 mm, 0.6 kg full.
  * body box 90 x 60 x 190 mm (0.5 kg); neck cylinder r 16 mm, z 190-210 mm (20 g);
    head box 80 x 34 x 50 mm, z 210-260 mm, centred 15 mm towards the nozzle (50 g);
    nozzle 16 mm cube at the head front; trigger 10 x 20 x 44 mm hanging under the
    head front (10 g each).
  Geoms in group 2.
-->
<mujoco>
  <worldbody>
    <body name="object">
      <freejoint name="object_free"/>
      <geom name="spray_body" type="box" size="0.045 0.03 0.095" pos="0 0 0.095" mass="0.5" group="2" rgba="0.2 0.6 0.9 1"/>
      <geom name="spray_neck" type="cylinder" size="0.016 0.01" pos="0 0 0.2" mass="0.02" group="2" rgba="0.9 0.9 0.9 1"/>
      <geom name="spray_head" type="box" size="0.04 0.017 0.025" pos="0.015 0 0.235" mass="0.05" group="2" rgba="0.95 0.95 0.2 1"/>
      <geom name="spray_nozzle" type="box" size="0.008 0.008 0.008" pos="0.063 0 0.245" mass="0.01" group="2" rgba="0.95 0.95 0.2 1"/>
      <geom name="spray_trigger" type="box" size="0.005 0.01 0.022" pos="0.045 0 0.195" mass="0.01" group="2" rgba="0.95 0.95 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
