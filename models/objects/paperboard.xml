<!-- Table 5.3: paperboard 0.1 mm, 1.00 g. 100 x 90 mm assumed (111 g/m2).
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
    <inertial pos="0 0 0" mass="0.001" diaginertia="6.750008333e-07 8.333341667e-07 1.508333333e-06"/>
    <geom name="object_visual" type="box" size="0.05 0.045 5e-05" material="paperboard" mass="0"/>
    <geom name="object_collision" class="object_collision" type="box" size="0.05 0.045 5e-05" mass="0"/>
    <site name="object_com" size="0.001" group="4"/>
    <!-- The point the thesis tracked and drove (its single marker's centre; Table 5.3): kept as a site.
         Marker board: 4 ArUco DICT_4X4_50 markers, printed black square 16 mm (site user =
         "id size_mm"), each on a white label 8/6 of its side (one module of quiet zone), camera-facing side,
         placed so that one is in full view for (nearly) every pose in the workspace (COM within 20 mm of O, any
         yaw, 0-30 deg inclination) although the passive fingertip covers the object around O: id 36 at (38, 33) mm, id 37 at (-38, 33) mm, id 38 at (-38, -33) mm, id 39 at (38, -33) mm.
         The tracker fits the object's pose to every visible one. Labels: `vfm make-markers` (models/assets). -->
    <site name="object_marker" pos="0 0.025 5e-05" size="0.001" group="4"/>
    <site name="object_marker_0" pos="0.038 0.033 5e-05" size="0.008 0.008 0.0001" type="box" group="4" user="36 16"/>
    <geom name="object_marker_0" class="object_marker" size="0.010667 0.010667 0.00002" pos="0.038 0.033 7e-05" material="aruco_id36" mass="0"/>
    <site name="object_marker_1" pos="-0.038 0.033 5e-05" size="0.008 0.008 0.0001" type="box" group="4" user="37 16"/>
    <geom name="object_marker_1" class="object_marker" size="0.010667 0.010667 0.00002" pos="-0.038 0.033 7e-05" material="aruco_id37" mass="0"/>
    <site name="object_marker_2" pos="-0.038 -0.033 5e-05" size="0.008 0.008 0.0001" type="box" group="4" user="38 16"/>
    <geom name="object_marker_2" class="object_marker" size="0.010667 0.010667 0.00002" pos="-0.038 -0.033 7e-05" material="aruco_id38" mass="0"/>
    <site name="object_marker_3" pos="0.038 -0.033 5e-05" size="0.008 0.008 0.0001" type="box" group="4" user="39 16"/>
    <geom name="object_marker_3" class="object_marker" size="0.010667 0.010667 0.00002" pos="0.038 -0.033 7e-05" material="aruco_id39" mass="0"/>
  </body>
</mujoco>
