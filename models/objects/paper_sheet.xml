<!-- Table 5.3: paper sheet 0.05 mm, 0.71 g. 100 x 90 mm assumed (79 g/m2 office paper).
     Frame: origin at the centre of mass, z along the pad normal (frame O's z), mid-plane at z = 0.
     The object moves in the plane of frame O (slides x, y, yaw) and along the normal (z) so that gravity
     and the grip load the contacts; tilting out of the plane is locked because the object is clamped
     flat between the pad and the ball. -->
<mujoco>
  <body name="object" childclass="object">
    <joint name="object_x" type="slide" axis="1 0 0" damping="1e-5"/>
    <joint name="object_y" type="slide" axis="0 1 0" damping="1e-5"/>
    <joint name="object_z" type="slide" axis="0 0 1" damping="1e-5"/>
    <joint name="object_yaw" type="hinge" axis="0 0 1" damping="1e-8"/>
    <inertial pos="0 0 0" mass="0.00071" diaginertia="4.792501479e-07 5.916668146e-07 1.070916667e-06"/>
    <geom name="object_visual" type="box" size="0.05 0.045 2.5e-05" material="paper" mass="0"/>
    <geom name="object_collision" class="object_collision" type="box" size="0.05 0.045 2.5e-05" mass="0"/>
    <site name="object_com" size="0.001" group="4"/>
    <!-- The point the thesis tracked and drove (its single marker's centre; Table 5.3): kept as a site.
         Marker board: 4 ArUco DICT_4X4_50 markers, printed black square 16 mm (site user =
         "id size_mm"), each on a white label 8/6 of its side (one module of quiet zone), camera-facing side,
         placed so that one is in full view for (nearly) every pose in the workspace (COM within 20 mm of O, any
         yaw, 0-30 deg inclination) although the passive fingertip covers the object around O: id 32 at (38, 33) mm, id 33 at (-38, 33) mm, id 34 at (-38, -33) mm, id 35 at (38, -33) mm.
         The tracker fits the object's pose to every visible one. Labels: `vfm make-markers` (models/assets). -->
    <site name="object_marker" pos="0 0.025 2.5e-05" size="0.001" group="4"/>
    <site name="object_marker_0" pos="0.038 0.033 2.5e-05" size="0.008 0.008 0.0001" type="box" group="4" user="32 16"/>
    <geom name="object_marker_0" class="object_marker" size="0.010667 0.010667 0.00002" pos="0.038 0.033 4.5e-05" material="aruco_id32" mass="0"/>
    <site name="object_marker_1" pos="-0.038 0.033 2.5e-05" size="0.008 0.008 0.0001" type="box" group="4" user="33 16"/>
    <geom name="object_marker_1" class="object_marker" size="0.010667 0.010667 0.00002" pos="-0.038 0.033 4.5e-05" material="aruco_id33" mass="0"/>
    <site name="object_marker_2" pos="-0.038 -0.033 2.5e-05" size="0.008 0.008 0.0001" type="box" group="4" user="34 16"/>
    <geom name="object_marker_2" class="object_marker" size="0.010667 0.010667 0.00002" pos="-0.038 -0.033 4.5e-05" material="aruco_id34" mass="0"/>
    <site name="object_marker_3" pos="0.038 -0.033 2.5e-05" size="0.008 0.008 0.0001" type="box" group="4" user="35 16"/>
    <geom name="object_marker_3" class="object_marker" size="0.010667 0.010667 0.00002" pos="0.038 -0.033 4.5e-05" material="aruco_id35" mass="0"/>
  </body>
</mujoco>
