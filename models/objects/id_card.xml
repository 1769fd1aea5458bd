<!-- Table 5.3: plastic ID card 0.6 mm, 3.77 g; ISO/IEC 7810 ID-1 outline 85.60 x 53.98 mm.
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
    <inertial pos="0 0 0" mass="0.00377" diaginertia="9.162231000e-07 2.302125367e-06 3.218122267e-06"/>
    <geom name="object_visual" type="box" size="0.0428 0.027 0.0003" material="pvc" mass="0"/>
    <geom name="object_collision" class="object_collision" type="box" size="0.0428 0.027 0.0003" mass="0"/>
    <site name="object_com" size="0.001" group="4"/>
    <!-- The point the thesis tracked and drove (its single marker's centre; Table 5.3): kept as a site.
         Marker board: 4 ArUco DICT_4X4_50 markers, printed black square 12 mm (site user =
         "id size_mm"), each on a white label 8/6 of its side (one module of quiet zone), camera-facing side,
         placed so that one is in full view for (nearly) every pose in the workspace (COM within 20 mm of O, any
         yaw, 0-30 deg inclination) although the passive fingertip covers the object around O: id 28 at (32, 18) mm, id 29 at (-32, 18) mm, id 30 at (-32, -18) mm, id 31 at (32, -18) mm.
         The tracker fits the object's pose to every visible one. Labels: `vfm make-markers` (models/assets). -->
    <site name="object_marker" pos="0 0.015 0.0003" size="0.001" group="4"/>
    <site name="object_marker_0" pos="0.032 0.018 0.0003" size="0.006 0.006 0.0001" type="box" group="4" user="28 12"/>
    <geom name="object_marker_0" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.032 0.018 0.00032" material="aruco_id28" mass="0"/>
    <site name="object_marker_1" pos="-0.032 0.018 0.0003" size="0.006 0.006 0.0001" type="box" group="4" user="29 12"/>
    <geom name="object_marker_1" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.032 0.018 0.00032" material="aruco_id29" mass="0"/>
    <site name="object_marker_2" pos="-0.032 -0.018 0.0003" size="0.006 0.006 0.0001" type="box" group="4" user="30 12"/>
    <geom name="object_marker_2" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.032 -0.018 0.00032" material="aruco_id30" mass="0"/>
    <site name="object_marker_3" pos="0.032 -0.018 0.0003" size="0.006 0.006 0.0001" type="box" group="4" user="31 12"/>
    <geom name="object_marker_3" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.032 -0.018 0.00032" material="aruco_id31" mass="0"/>
  </body>
</mujoco>
