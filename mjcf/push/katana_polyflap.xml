<!--
  spamplan: the pushing world of thesis Ch. 5 (§5.4.1, Fig. 5.3) — a five-axis
  arm "modelled after the Neuronics Katana 320" with a single rigid finger and
  a spherical tip, beside the L-shaped polyflap on a table.

  Table, polyflap, solver and contact settings are those of finger_polyflap.xml
  (same names, sizes, masses; see the sources listed there). Only the arm is new.

  Frames: world z up; the table top is the plane z = 0; the polyflap starts at
  the origin. Units: metres, kilograms, seconds, radians.

  Arm geometry (Katana 6M180 / Katana 300 class; facts from Neuronics'
  KNI analytical kinematics for the 6M180 and the Katana URDF "values from the
  katana manual"):
  * shoulder axis 0.2015 m above the base plate;
  * upper arm (shoulder -> elbow) 0.190 m, forearm (elbow -> wrist pitch) 0.139 m,
    wrist pitch -> tool flange 0.1473 m;
  * the gripper is replaced by a rigid finger: 0.10 m from the flange to the
    centre of the 1 cm fingertip sphere, so wrist pitch -> tip = 0.2473 m.
  Joint ranges: the KNI angle offset/stop pairs of the 6M180, re-expressed about
  our zero pose (the arm straight up, "candle"):
  * j1 base yaw,    about z:      6.04 rad of travel   -> [-3.02, 3.02]
  * j2 shoulder,    about y:      -15.7..124.3 deg elevation -> [-0.598, 1.846]
                                  (0 = upper arm vertical, + leans forward)
  * j3 elbow,       about y:      250 deg of travel    -> [-2.222, 2.141]
  * j4 wrist pitch, about y:      230 deg of travel    -> [-1.980, 2.030]
  * j5 wrist roll,  about the finger axis: 342 deg     -> [-2.985, 2.985]
  The finger lies on the roll axis, so j5 does not move the tip (a sphere):
  the tip position has 4 effective joints, one redundant one used by the IK
  to keep the finger pointing down (src/push/katana.rs).
  Masses are lighter than the real 4.3 kg arm (2.05 kg in motion): enough that
  gravity matters for tracking, small enough that the position servos hold the
  home pose to well under 2 mm.

  Placement: the base stands on the table at x = -0.32 m, looking along +x, so the
  polyflap at the origin is 0.32 m in front of the base axis, in the middle of
  the push envelope (0.18..0.48 m from the axis; IK with the finger pointing
  down reaches 0.16..0.52 m at tip heights 0.005..0.10 m, see
  examples/katana_reach.rs and katana::Envelope).

  Contacts: arm geoms have contype 2 / conaffinity 1: they collide with the
  table and polyflap (contype 1) but never with each other (2 & 1 = 0). The
  base plate is welded to the world, so it never touches the table; the yaw
  column does not collide at all (see there). Six arm geoms take part:
  plate, upper arm, forearm, wrist, finger shaft, fingertip.

  Servos: position actuators, kp sized so a 1 N push (0.2 kg at mu 0.5) costs
  well under a millimetre of tip error; joint damping near critical and motor
  armature (the Katana's harmonic drives) keep them stable at 2 ms with the
  implicit integrator.
-->
<mujoco model="katana_polyflap">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicit" cone="elliptic" solver="Newton" iterations="50" tolerance="1e-10"/>
  <size nconmax="60" njmax="200"/>

  <default>
    <geom solref="0.004 1" solimp="0.95 0.99 0.001" condim="4" friction="0.5 0.005 0.0001"/>
    <joint damping="0"/>
    <default class="arm">
      <geom contype="2" conaffinity="1" rgba="0.75 0.75 0.78 1"/>
      <joint type="hinge"/>
    </default>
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
    <!-- Table: 1.2 x 0.8 m top (drawn), its upper face at z = 0. A plane, not a box:
         MuJoCo 2.2.2's box-box collider returns phantom contacts a flange-width deep
         for a yawed flange resting flat on a box table (e.g. yaw -0.45 rad at
         (-0.02, -0.14)), which eject the polyflap at ~7 m/s within 0.4 s of rest
         (the same bug as google-deepmind/mujoco#3476); box-plane is exact. The
         plane is infinite for collisions; the workspace keeps the object on the top. -->
    <geom name="table" type="plane" size="0.6 0.4 0.02" pos="0 0 0" material="wood"/>

    <!-- Polyflap: body frame on the fold line, flange_a flat along +x, flange_b up along +z. -->
    <body name="polyflap" pos="0 0 0">
      <freejoint name="polyflap_free"/>
      <geom name="flange_a" type="box" size="0.05 0.05 0.0025" pos="0.05 0 0.0025" mass="0.1" rgba="0.85 0.2 0.2 1"/>
      <geom name="flange_b" type="box" size="0.0025 0.05 0.05" pos="0.0025 0 0.05" mass="0.1" rgba="0.2 0.35 0.85 1"/>
      <site name="polyflap_origin" pos="0 0 0" size="0.004"/>
    </body>

    <!-- Katana: static base plate; the chain below it. Zero pose = arm straight up. -->
    <body name="katana_base" pos="-0.32 0 0" childclass="arm">
      <geom name="katana_plate" type="cylinder" size="0.07 0.005" pos="0 0 0.005" rgba="0.3 0.3 0.32 1"/>
      <body name="katana_link1" pos="0 0 0">
        <joint name="katana_j1" axis="0 0 1" range="-3.02 3.02" damping="25" armature="0.05"/>
        <!-- The column only turns about its own axis, so it can never reach the table,
             and the polyflap stays outside r = 0.05 m in the envelope: no collisions,
             one narrow-phase test per step saved. -->
        <geom name="katana_column" type="capsule" fromto="0 0 0.06 0 0 0.15" size="0.05" mass="0.6" contype="0" conaffinity="0"/>
        <body name="katana_link2" pos="0 0 0.2015">
          <joint name="katana_j2" axis="0 1 0" range="-0.598 1.846" damping="40" armature="0.1"/>
          <geom name="katana_upperarm" type="capsule" fromto="0 0 0 0 0 0.19" size="0.03" mass="0.6"/>
          <body name="katana_link3" pos="0 0 0.19">
            <joint name="katana_j3" axis="0 1 0" range="-2.222 2.141" damping="25" armature="0.05"/>
            <geom name="katana_forearm" type="capsule" fromto="0 0 0 0 0 0.139" size="0.025" mass="0.4"/>
            <body name="katana_link4" pos="0 0 0.139">
              <joint name="katana_j4" axis="0 1 0" range="-1.98 2.03" damping="8" armature="0.02"/>
              <!-- Wrist housing up to the flange; it is coaxial with the roll joint, so it
                   lives on this body and the arm has one collision geom fewer. -->
              <geom name="katana_wrist" type="capsule" fromto="0 0 0 0 0 0.1473" size="0.025" mass="0.4"/>
              <body name="katana_link5" pos="0 0 0.1">
                <joint name="katana_j5" axis="0 0 1" range="-2.985 2.985" damping="2" armature="0.01"/>
                <geom name="finger" type="capsule" fromto="0 0 0.0473 0 0 0.1473" size="0.006" mass="0.03" rgba="0.9 0.9 0.2 1"/>
                <geom name="fingertip" type="sphere" size="0.01" pos="0 0 0.1473" mass="0.02" rgba="0.9 0.9 0.2 1"/>
                <!-- Site z axis = finger axis (wrist -> tip): the IK reads the finger direction here. -->
                <site name="fingertip" pos="0 0 0.1473" size="0.004"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="katana_j1" joint="katana_j1" kp="1500" ctrlrange="-3.02 3.02"/>
    <position name="katana_j2" joint="katana_j2" kp="3000" ctrlrange="-0.598 1.846"/>
    <position name="katana_j3" joint="katana_j3" kp="2000" ctrlrange="-2.222 2.141"/>
    <position name="katana_j4" joint="katana_j4" kp="800" ctrlrange="-1.98 2.03"/>
    <position name="katana_j5" joint="katana_j5" kp="200" ctrlrange="-2.985 2.985"/>
  </actuator>

  <sensor>
    <framepos name="polyflap_pos" objtype="body" objname="polyflap"/>
    <framequat name="polyflap_quat" objtype="body" objname="polyflap"/>
    <touch name="fingertip_touch" site="fingertip"/>
  </sensor>
</mujoco>
