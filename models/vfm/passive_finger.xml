<!-- The passive finger on the 2F-85's -x fingertip: a roller-ball transfer unit facing the VFM pad.
     The ball rolls, so its contact is modelled frictionless (condim 1; a frictional ball chatters). -->
<mujoco>
  <body name="passive_mount" pos="0.0249 0 0.030" euler="0 90 0" childclass="vfm">
    <geom class="vfm_visual" type="cylinder" size="0.005 0.0032" pos="0 0 0.0032" material="vfm_housing"/>
    <geom name="passive_ball" class="vfm_contact" type="sphere" size="0.0025" pos="0 0 0.0065" material="vfm_metal"/>
    <!-- Reference marker for frame O: ArUco DICT_4X4_50 id 0, 20 mm printed black square (site user =
         "id size_mm") on a 1 mm flag that the roller-ball housing carries beside the finger, flush with
         the housing's face: 3.6 mm above the object's top face whatever the object (the ball rides on
         it), so the two markers are nearly coplanar and the planar pose barely depends on their normal,
         the poorly measured part of a small marker's pose. The object hides the VFM finger below it,
         and the fingertip above hides everything under it: the flag sits beside the fingertip (30 mm
         to O's -y), in view; on the side the fingertip leans away from at positive inclinations. The fingertips stay parallel and face each other, so the flag's in-plane
         pose in frame O is fixed. Site frame = frame O's axes (mount x = -O x, mount z = -O z). -->
    <geom name="reference_marker_arm" class="vfm_visual" type="box" size="0.003 0.006 0.0005" pos="0 -0.010 0.0059" material="vfm_housing"/>
    <geom name="reference_marker_plate" class="vfm_visual" type="box" size="0.015 0.015 0.0005" pos="0 -0.030 0.0059" material="marker_plate"/>
    <site name="reference_marker" pos="0 -0.030 0.0054" euler="0 180 0" size="0.01 0.01 0.0001" type="box" group="4" user="0 20"/>
    <geom name="reference_marker" class="vfm_visual" type="box" size="0.013333 0.013333 0.00002" pos="0 -0.030 0.00538" euler="0 180 0" material="aruco_id0"/>
  </body>
</mujoco>
