<!-- Test robot for the grasp planner (tests/grasp_planning.rs): a 4-DoF arm
     (base yaw, shoulder, elbow and wrist pitch) with a 2-finger hand (one
     hinge per finger) on a table whose top is z = 0. Links are boxes,
     capsules and a cylinder so every supported geom kind is exercised.
     Fingertip sites sit on the inner pads; their z axis is the pad normal. -->
<mujoco model="prm_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002"/>
  <worldbody>
    <!-- thick table: MuJoCo misses a capsule that passes right through a thin slab -->
    <geom name="table" type="box" pos="0.3 0 -0.2" size="0.9 0.9 0.2"/>
    <body name="base" pos="0 0 0.02">
      <joint name="j0" type="hinge" axis="0 0 1" range="-2.6 2.6"/>
      <geom name="g_base" type="cylinder" size="0.06 0.04" pos="0 0 0.05"/>
      <body name="upper" pos="0 0 0.12">
        <joint name="j1" type="hinge" axis="0 1 0" range="-1.8 1.8"/>
        <geom name="g_upper" type="capsule" fromto="0 0 0 0 0 0.35" size="0.035"/>
        <body name="fore" pos="0 0 0.35">
          <joint name="j2" type="hinge" axis="0 1 0" range="-2.4 2.4"/>
          <geom name="g_fore" type="capsule" fromto="0 0 0 0 0 0.3" size="0.03"/>
          <body name="hand" pos="0 0 0.3">
            <joint name="j3" type="hinge" axis="0 1 0" range="-2.0 2.0"/>
            <site name="wrist" pos="0 0 0.04"/>
            <geom name="g_palm" type="box" pos="0 0 0.04" size="0.025 0.06 0.02"/>
            <body name="finger_l" pos="0 0.045 0.06">
              <joint name="jf1" type="hinge" axis="1 0 0" range="-0.3 0.45"/>
              <geom name="g_finger_l" type="box" pos="0 0 0.04" size="0.012 0.008 0.04"/>
              <site name="tip_l" pos="0 -0.008 0.07" zaxis="0 -1 0"/>
            </body>
            <body name="finger_r" pos="0 -0.045 0.06">
              <joint name="jf2" type="hinge" axis="1 0 0" range="-0.45 0.3"/>
              <geom name="g_finger_r" type="box" pos="0 0 0.04" size="0.012 0.008 0.04"/>
              <site name="tip_r" pos="0 0.008 0.07" zaxis="0 1 0"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
