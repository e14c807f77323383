<!--
  spamplan: the grasping world of thesis Ch. 6-7 (Sec. 1.3.2, 7.4.2) without an object.
  A table and a 6-DoF arm modelled after the KUKA KR 5 sixx R850 carrying a
  five-finger hand modelled after the DLR/HIT Hand II: 6 arm + 15 actuated hand
  joints = 21 DoF (the thesis's count), 20 hand joints in all (4 per finger, the
  distal one coupled 1:1 to the middle one).  Objects are added at run time by
  spamplan::grasp::GraspWorld::compose (they live in mjcf/objects/).

  Frames: world z up; the table top is the plane z = 0 (as in mjcf/push).
  Units: metres, kilograms, seconds, radians.

  Table: collision geom "table" is a plane at z = 0 (MuJoCo's plane colliders give
  multi-point contacts for boxes AND standing cylinders; box-vs-cylinder in 2.2.2
  goes through the general convex collider with one contact, which rocks).  Its
  size 0.6 x 0.5 m only bounds rendering and rays; a visual box under it gives the
  table its 1.2 x 1.0 m look.  mjcf/grasp/table.xml holds the same table alone
  (used for object-only worlds): keep the two in sync (tests compare them).

  Arm (KUKA KR 5 sixx R850; link lengths as in Golem's KukaKR5Sixx chain model,
  L0 0.335, L10 0.075, L11 0.365, L20 0.09, L21 0.405, L3 0.08):
  * base at world (-0.6, 0, 0), i.e. 0.6 m behind the middle of the object
    region, mounted flush with the table top (pedestal).
  * A1 vertical, 0.335 m up to the A2 axis, A2 0.075 m in front of A1;
    upper arm (A2-A3) 0.365 m; elbow offset 0.09 m; A3 to wrist centre (A5) 0.405 m;
    A5 to flange 0.08 m.  Reach at the wrist centre 0.845 m (+ flange 0.925).
  * zero configuration: arm stretched horizontally along +x (as in Golem); axis
    signs follow KUKA's (A1 about -z, A2/A3/A5 positive = downwards).
  * joint ranges from the KR 5 sixx R650/R850 specification: A1 +-170 deg,
    A2 -190..+45 deg, A3 -120..+156 deg, A4 +-185 deg, A5 +-120 deg, A6 +-350 deg.
  * masses: 6 / 5 / 3 / 2 / 0.8 / 0.2 kg for links 1-6 (robot 29 kg in all,
    of which ~12 kg is the fixed base).
  * home configuration = the zero configuration (qpos0, ctrl 0): arm stretched
    along +x at the A4 height 0.425 m, palm facing down, fingertips at x ~ 0.55;
    the arm passes >= 0.1 m above the tallest object (0.26 m) anywhere in the
    object region, so a freshly loaded world holds its home pose with ctrl = 0.
    "ready" (A1..A6 = 0 -1.4 1.7 0 1.2 0, spamplan::grasp::ARM_READY) points the
    hand down, wrist centre ~0.66 m above the table, fingertips ~0.35 m above it.
    No <keyframe>: a key's qpos length would break once an object is composed in.
  * armature 0.05-1 kg m^2 stands for the reflected rotor inertia of the geared
    drives; it also keeps the stiff position servos stable at dt = 2 ms
    (omega*dt <= 0.3 for every joint).
  * servos: position actuators, kp 20000 / 20000 / 10000 / 2000 / 2000 / 1000 N m/rad,
    joint damping 400 / 400 / 200 / 40 / 40 / 20 N m s/rad (about critical, and
    integrated implicitly).  Gravity at A2 is ~50 N m stretched out, so the sag
    is <= 2.5 mrad at A2 (a few mm at the hand).  No gravcomp in 2.2.2.

  Hand (DLR/HIT Hand II: five identical fingers, 3 DoF + 1 coupled joint each):
  * hand frame "hand_base" at the flange: z = approach (along the fingers),
    x = palm normal (the side fingers curl to), y = towards the thumb side.
  * palm box 40 x 100 x 110 mm (x, y, z), 0.8 kg; fingers at z = 0.12 in a row
    along y, 28 mm apart (index +0.042, middle +0.014, ring -0.014, little -0.042).
  * thumb: same finger on a mount 60 mm in front of the palm at z = 0.10,
    turned 180 deg about z (it curls back towards the fingers) and tilted 20 deg
    forwards: the open hand spans ~0.09 m between finger and thumb pads, and with
    the thumb upright (prox 20 deg) the pads are 42 mm apart.
  * finger links (Golem DLRHandIIChain: L0 55, L1 25, L2 25 mm): proximal 55 mm
    capsule r 10 mm (60 g), middle 25 mm r 9 mm (30 g), distal 25 mm to the tip
    r 9 mm (20 g).  Hand ~1.4 kg (DLR/HIT II: 1.5 kg).
  * joints per finger: <f>_abd (about finger x, +-15 deg, the ROS description of
    the DLR/HIT II), <f>_prox and <f>_mid flexion (about finger y, 0..90 deg),
    <f>_dist (0..90 deg) coupled to <f>_mid by <equality><joint> polycoef 0 1.
  * finger servos kp 5 N m/rad, forcerange +-1.5 N m (~10 N at the fingertip,
    the DLR/HIT II's rated fingertip force), damping 0.1, armature 1e-3.
  * sites <f>_tip on each distal pad: z axis = pad normal, out of the pad.
  * sensors <f>_<joint>_torque: actuatorfrc of the 15 hand actuators (N m),
    filtered later for contact detection (thesis Alg. 5).

  Collision filtering: robot geoms contype 2 conaffinity 1, so they never collide
  with each other (2 & 1 = 0) but do with the table and objects (contype 1,
  conaffinity 1, the defaults).  Geom groups: table 0, robot 1, objects 2.

  Friction 0.8 sliding: rubber-coated fingertips on plastic (the push scene's
  0.5 is cardboard on wood); torsional 0.005, rolling 1e-4.

  Solver: as mjcf/push (shared/MUJOCO-2.2.md): dt 2 ms, implicit, elliptic cones,
  Newton 50 iterations, solref 0.004 1, solimp 0.95 0.99 0.001, condim 4.
  nconmax 60 / njmax 400 keep one mjData small.
-->
<mujoco model="grasp_robot">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicit" cone="elliptic" solver="Newton" iterations="50" tolerance="1e-10"/>
  <size nconmax="60" njmax="400"/>

  <default>
    <geom solref="0.004 1" solimp="0.95 0.99 0.001" condim="4" friction="0.8 0.005 0.0001"/>
    <default class="robot">
      <geom group="1" contype="2" conaffinity="1" rgba="0.95 0.55 0.1 1"/>
    </default>
    <default class="finger">
      <geom type="capsule" group="1" contype="2" conaffinity="1" rgba="0.3 0.3 0.35 1"/>
    </default>
    <default class="abd">
      <joint axis="1 0 0" range="-0.261799 0.261799" damping="0.1" armature="0.001"/>
      <position kp="5" ctrlrange="-0.261799 0.261799" forcerange="-1.5 1.5"/>
    </default>
    <default class="flex">
      <joint axis="0 1 0" range="0 1.570796" damping="0.1" armature="0.001"/>
      <position kp="5" ctrlrange="0 1.570796" forcerange="-1.5 1.5"/>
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
    <light pos="0 0 2" dir="0 0 -1" directional="true"/>
    <geom name="table" type="plane" size="0.6 0.5 0.01" material="wood"/>
    <geom name="table_body" type="box" size="0.6 0.5 0.02" pos="0 0 -0.0201" contype="0" conaffinity="0" material="wood"/>

    <body name="kr5_base" pos="-0.6 0 0">
      <geom name="kr5_base_geom" class="robot" type="cylinder" size="0.11 0.05" pos="0 0 0.05" mass="12"/>
      <body name="kr5_link1" pos="0 0 0.1">
        <joint name="a1" axis="0 0 -1" range="-2.96706 2.96706" damping="400" armature="1"/>
        <geom name="kr5_link1_geom" class="robot" type="cylinder" size="0.09 0.09" pos="0.02 0 0.09" mass="6"/>
        <body name="kr5_link2" pos="0.075 0 0.235">
          <joint name="a2" axis="0 1 0" range="-3.31613 0.785398" damping="400" armature="1"/>
          <geom name="kr5_link2_geom" class="robot" type="capsule" fromto="0 0 0 0.365 0 0" size="0.06" mass="5"/>
          <body name="kr5_link3" pos="0.365 0 0">
            <joint name="a3" axis="0 1 0" range="-2.094395 2.722714" damping="200" armature="0.5"/>
            <geom name="kr5_link3_geom" class="robot" type="capsule" fromto="0 0 0 0.1 0 0.09" size="0.05" mass="3"/>
            <body name="kr5_link4" pos="0.1 0 0.09">
              <joint name="a4" axis="1 0 0" range="-3.228859 3.228859" damping="40" armature="0.1"/>
              <geom name="kr5_link4_geom" class="robot" type="capsule" fromto="0 0 0 0.27 0 0" size="0.045" mass="2"/>
              <body name="kr5_link5" pos="0.305 0 0">
                <joint name="a5" axis="0 1 0" range="-2.094395 2.094395" damping="40" armature="0.1"/>
                <geom name="kr5_link5_geom" class="robot" type="capsule" fromto="0 -0.03 0 0 0.03 0" size="0.04" mass="0.8"/>
                <body name="kr5_link6" pos="0.05 0 0">
                  <joint name="a6" axis="1 0 0" range="-6.108652 6.108652" damping="20" armature="0.05"/>
                  <geom name="kr5_flange" class="robot" type="cylinder" fromto="0 0 0 0.03 0 0" size="0.035" mass="0.2"/>
                  <site name="flange" pos="0.03 0 0" size="0.005"/>
                  <body name="hand_base" pos="0.03 0 0" quat="0.707107 0 0.707107 0">
                    <site name="hand_base" pos="0 0 0" size="0.005"/>
                    <geom name="hand_wrist" class="robot" type="cylinder" fromto="0 0 0 0 0 0.01" size="0.03" mass="0.05"/>
                    <geom name="palm" class="robot" type="box" size="0.02 0.05 0.055" pos="0 0 0.065" mass="0.8" rgba="0.3 0.3 0.35 1"/>
                    <geom name="thumb_mount" class="robot" type="box" size="0.02 0.012 0.012" pos="0.04 0.02 0.1" mass="0.05" rgba="0.3 0.3 0.35 1"/>
                <body name="thumb_knuckle" pos="0.06 0.02 0.1" quat="0 0.173648 0 0.984808">
                  <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
                  <joint name="thumb_abd" class="abd"/>
                  <body name="thumb_prox">
                    <joint name="thumb_prox" class="flex"/>
                    <geom name="thumb_prox_geom" class="finger" fromto="0 0 0 0 0 0.055" size="0.01" mass="0.06"/>
                    <body name="thumb_mid" pos="0 0 0.055">
                      <joint name="thumb_mid" class="flex"/>
                      <geom name="thumb_mid_geom" class="finger" fromto="0 0 0 0 0 0.025" size="0.009" mass="0.03"/>
                      <body name="thumb_dist" pos="0 0 0.025">
                        <joint name="thumb_dist" class="flex"/>
                        <geom name="thumb_dist_geom" class="finger" fromto="0 0 0 0 0 0.016" size="0.009" mass="0.02"/>
                        <site name="thumb_tip" pos="0.009 0 0.014" quat="0.707107 0 0.707107 0" size="0.003"/>
                      </body>
                    </body>
                  </body>
                </body>
                <body name="index_knuckle" pos="0 0.042 0.12" quat="1 0 0 0">
                  <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
                  <joint name="index_abd" class="abd"/>
                  <body name="index_prox">
                    <joint name="index_prox" class="flex"/>
                    <geom name="index_prox_geom" class="finger" fromto="0 0 0 0 0 0.055" size="0.01" mass="0.06"/>
                    <body name="index_mid" pos="0 0 0.055">
                      <joint name="index_mid" class="flex"/>
                      <geom name="index_mid_geom" class="finger" fromto="0 0 0 0 0 0.025" size="0.009" mass="0.03"/>
                      <body name="index_dist" pos="0 0 0.025">
                        <joint name="index_dist" class="flex"/>
                        <geom name="index_dist_geom" class="finger" fromto="0 0 0 0 0 0.016" size="0.009" mass="0.02"/>
                        <site name="index_tip" pos="0.009 0 0.014" quat="0.707107 0 0.707107 0" size="0.003"/>
                      </body>
                    </body>
                  </body>
                </body>
                <body name="middle_knuckle" pos="0 0.014 0.12" quat="1 0 0 0">
                  <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
                  <joint name="middle_abd" class="abd"/>
                  <body name="middle_prox">
                    <joint name="middle_prox" class="flex"/>
                    <geom name="middle_prox_geom" class="finger" fromto="0 0 0 0 0 0.055" size="0.01" mass="0.06"/>
                    <body name="middle_mid" pos="0 0 0.055">
                      <joint name="middle_mid" class="flex"/>
                      <geom name="middle_mid_geom" class="finger" fromto="0 0 0 0 0 0.025" size="0.009" mass="0.03"/>
                      <body name="middle_dist" pos="0 0 0.025">
                        <joint name="middle_dist" class="flex"/>
                        <geom name="middle_dist_geom" class="finger" fromto="0 0 0 0 0 0.016" size="0.009" mass="0.02"/>
                        <site name="middle_tip" pos="0.009 0 0.014" quat="0.707107 0 0.707107 0" size="0.003"/>
                      </body>
                    </body>
                  </body>
                </body>
                <body name="ring_knuckle" pos="0 -0.014 0.12" quat="1 0 0 0">
                  <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
                  <joint name="ring_abd" class="abd"/>
                  <body name="ring_prox">
                    <joint name="ring_prox" class="flex"/>
                    <geom name="ring_prox_geom" class="finger" fromto="0 0 0 0 0 0.055" size="0.01" mass="0.06"/>
                    <body name="ring_mid" pos="0 0 0.055">
                      <joint name="ring_mid" class="flex"/>
                      <geom name="ring_mid_geom" class="finger" fromto="0 0 0 0 0 0.025" size="0.009" mass="0.03"/>
                      <body name="ring_dist" pos="0 0 0.025">
                        <joint name="ring_dist" class="flex"/>
                        <geom name="ring_dist_geom" class="finger" fromto="0 0 0 0 0 0.016" size="0.009" mass="0.02"/>
                        <site name="ring_tip" pos="0.009 0 0.014" quat="0.707107 0 0.707107 0" size="0.003"/>
                      </body>
                    </body>
                  </body>
                </body>
                <body name="little_knuckle" pos="0 -0.042 0.12" quat="1 0 0 0">
                  <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
                  <joint name="little_abd" class="abd"/>
                  <body name="little_prox">
                    <joint name="little_prox" class="flex"/>
                    <geom name="little_prox_geom" class="finger" fromto="0 0 0 0 0 0.055" size="0.01" mass="0.06"/>
                    <body name="little_mid" pos="0 0 0.055">
                      <joint name="little_mid" class="flex"/>
                      <geom name="little_mid_geom" class="finger" fromto="0 0 0 0 0 0.025" size="0.009" mass="0.03"/>
                      <body name="little_dist" pos="0 0 0.025">
                        <joint name="little_dist" class="flex"/>
                        <geom name="little_dist_geom" class="finger" fromto="0 0 0 0 0 0.016" size="0.009" mass="0.02"/>
                        <site name="little_tip" pos="0.009 0 0.014" quat="0.707107 0 0.707107 0" size="0.003"/>
                      </body>
                    </body>
                  </body>
                </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <joint name="thumb_couple" joint1="thumb_dist" joint2="thumb_mid" polycoef="0 1 0 0 0"/>
    <joint name="index_couple" joint1="index_dist" joint2="index_mid" polycoef="0 1 0 0 0"/>
    <joint name="middle_couple" joint1="middle_dist" joint2="middle_mid" polycoef="0 1 0 0 0"/>
    <joint name="ring_couple" joint1="ring_dist" joint2="ring_mid" polycoef="0 1 0 0 0"/>
    <joint name="little_couple" joint1="little_dist" joint2="little_mid" polycoef="0 1 0 0 0"/>
  </equality>

  <actuator>
    <position name="a1" joint="a1" kp="20000" ctrlrange="-2.96706 2.96706"/>
    <position name="a2" joint="a2" kp="20000" ctrlrange="-3.31613 0.785398"/>
    <position name="a3" joint="a3" kp="10000" ctrlrange="-2.094395 2.722714"/>
    <position name="a4" joint="a4" kp="2000" ctrlrange="-3.228859 3.228859"/>
    <position name="a5" joint="a5" kp="2000" ctrlrange="-2.094395 2.094395"/>
    <position name="a6" joint="a6" kp="1000" ctrlrange="-6.108652 6.108652"/>
    <position name="thumb_abd" joint="thumb_abd" class="abd"/>
    <position name="thumb_prox" joint="thumb_prox" class="flex"/>
    <position name="thumb_mid" joint="thumb_mid" class="flex"/>
    <position name="index_abd" joint="index_abd" class="abd"/>
    <position name="index_prox" joint="index_prox" class="flex"/>
    <position name="index_mid" joint="index_mid" class="flex"/>
    <position name="middle_abd" joint="middle_abd" class="abd"/>
    <position name="middle_prox" joint="middle_prox" class="flex"/>
    <position name="middle_mid" joint="middle_mid" class="flex"/>
    <position name="ring_abd" joint="ring_abd" class="abd"/>
    <position name="ring_prox" joint="ring_prox" class="flex"/>
    <position name="ring_mid" joint="ring_mid" class="flex"/>
    <position name="little_abd" joint="little_abd" class="abd"/>
    <position name="little_prox" joint="little_prox" class="flex"/>
    <position name="little_mid" joint="little_mid" class="flex"/>
  </actuator>

  <sensor>
    <actuatorfrc name="thumb_abd_torque" actuator="thumb_abd"/>
    <actuatorfrc name="thumb_prox_torque" actuator="thumb_prox"/>
    <actuatorfrc name="thumb_mid_torque" actuator="thumb_mid"/>
    <actuatorfrc name="index_abd_torque" actuator="index_abd"/>
    <actuatorfrc name="index_prox_torque" actuator="index_prox"/>
    <actuatorfrc name="index_mid_torque" actuator="index_mid"/>
    <actuatorfrc name="middle_abd_torque" actuator="middle_abd"/>
    <actuatorfrc name="middle_prox_torque" actuator="middle_prox"/>
    <actuatorfrc name="middle_mid_torque" actuator="middle_mid"/>
    <actuatorfrc name="ring_abd_torque" actuator="ring_abd"/>
    <actuatorfrc name="ring_prox_torque" actuator="ring_prox"/>
    <actuatorfrc name="ring_mid_torque" actuator="ring_mid"/>
    <actuatorfrc name="little_abd_torque" actuator="little_abd"/>
    <actuatorfrc name="little_prox_torque" actuator="little_prox"/>
    <actuatorfrc name="little_mid_torque" actuator="little_mid"/>
  </sensor>

</mujoco>
