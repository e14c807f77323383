<!--
  spamplan: the pushing world of thesis Ch. 5 in its simplest form.
  A table, the L-shaped polyflap on a free joint, and a single spherical
  fingertip driven along Cartesian paths by three position-controlled slide
  joints (the arm of the push issue replaces the slides with a 5-axis Katana).

  Frames: world z up; the table top is the plane z = 0.
  Units: metres, kilograms, seconds.

  Sources of the numbers:
  * polyflap: two 10 x 10 x 0.5 cm flanges at 90 degrees, 0.1 kg each
    (SPEC.md Part 1; shared/MUJOCO-2.2.md "Settings that gave stable pushing").
  * fingertip: 1 cm radius sphere (ibid.).
  * solver: timestep 2 ms, implicit integrator, elliptic cones, Newton with
    50 iterations, solref 0.004 (= 2 x timestep, the 2.2.2 clamp) and solimp
    0.95 0.99 0.001, condim 4 (ibid.): stable for sliding, tipping and fast pushes.
  * friction: 0.5 sliding between cardboard-like flanges and a wooden table is
    the PhysX-era Golem default for static/dynamic friction; torsional 0.005.
  * nconmax/njmax kept small so one mjData is ~0.4 MB (MUJOCO-2.2.md).
-->
<mujoco model="finger_polyflap">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicit" cone="elliptic" solver="Newton" iterations="50" tolerance="1e-10"/>
  <size nconmax="40" njmax="150"/>

  <default>
    <geom solref="0.004 1" solimp="0.95 0.99 0.001" condim="4" friction="0.5 0.005 0.0001"/>
    <joint damping="0"/>
  </default>

  <visual>
    <global offwidth="800" offheight="600"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" width="256" height="256" rgb1=".55 .45 .35" rgb2=".5 .4 .3"/>
    <material name="wood" texture="grid" texrepeat="8 8"/>
  </asset>

  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <!-- Table: its upper face is the plane z = 0 (drawn 1.2 x 0.8 m). A plane, not a box:
         MuJoCo 2.2.2's box-box collider produced a spurious 0.7 m-deep contact between
         the table box and a flat flange, launching the polyflap (seen with the polyflap
         resting on flange_b); plane-box contacts are robust. -->
    <geom name="table" type="plane" size="0.6 0.4 0.01" material="wood"/>

    <!-- Polyflap: body frame on the fold line, flange_a flat along +x, flange_b up along +z. -->
    <body name="polyflap" pos="0 0 0">
      <freejoint name="polyflap_free"/>
      <geom name="flange_a" type="box" size="0.05 0.05 0.0025" pos="0.05 0 0.0025" mass="0.1" rgba="0.85 0.2 0.2 1"/>
      <geom name="flange_b" type="box" size="0.0025 0.05 0.05" pos="0.0025 0 0.05" mass="0.1" rgba="0.2 0.35 0.85 1"/>
      <site name="polyflap_origin" pos="0 0 0" size="0.004"/>
    </body>

    <!-- Fingertip: slides along x, y, z; starts 10 cm behind the fold, 2 cm up. -->
    <body name="finger" pos="-0.1 0 0.02">
      <joint name="finger_x" type="slide" axis="1 0 0" range="-0.4 0.4" damping="20"/>
      <joint name="finger_y" type="slide" axis="0 1 0" range="-0.4 0.4" damping="20"/>
      <joint name="finger_z" type="slide" axis="0 0 1" range="-0.02 0.4" damping="20"/>
      <geom name="fingertip" type="sphere" size="0.01" mass="0.05" rgba="0.9 0.9 0.2 1"/>
      <site name="fingertip" pos="0 0 0" size="0.004"/>
    </body>
  </worldbody>

  <actuator>
    <position name="finger_x" joint="finger_x" kp="2000" ctrlrange="-0.4 0.4"/>
    <position name="finger_y" joint="finger_y" kp="2000" ctrlrange="-0.4 0.4"/>
    <position name="finger_z" joint="finger_z" kp="2000" ctrlrange="-0.02 0.4"/>
  </actuator>

  <sensor>
    <framepos name="polyflap_pos" objtype="xbody" objname="polyflap"/>
    <framequat name="polyflap_quat" objtype="xbody" objname="polyflap"/>
    <touch name="fingertip_touch" site="fingertip"/>
  </sensor>
</mujoco>
