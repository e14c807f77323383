<!--
  spamplan: the grasping table alone (thesis Sec. 7.4.2: the model cloud of an
  object is built from views of the object on the table, no robot in the way).
  Used by spamplan::grasp::GraspWorld::object_only, which adds one object.

  Same frames, solver settings, defaults and table as mjcf/grasp/robot.xml (see its
  header for every number's source); keep the two in sync (tests compare them).
  Table: plane "table" at z = 0 (collision), visual box under it.
-->
<mujoco model="grasp_table">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicit" cone="elliptic" solver="Newton" iterations="50" tolerance="1e-10"/>
  <size nconmax="60" njmax="400"/>

  <default>
    <geom solref="0.004 1" solimp="0.95 0.99 0.001" condim="4" friction="0.8 0.005 0.0001"/>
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
  </worldbody>
</mujoco>
