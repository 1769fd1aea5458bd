<!-- Table 5.3: single-wall corrugated cardboard 3.8 mm, 3.1 g. 80 x 78 mm assumed (~500 g/m2).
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
    <inertial pos="0 0 0" mass="0.0031" diaginertia="1.575430333e-06 1.657063667e-06 3.225033333e-06"/>
    <geom name="object_visual" type="box" size="0.04 0.039 0.0019" material="cardboard" mass="0"/>
    <geom name="object_collision" class="object_collision" type="box" size="0.04 0.039 0.0019" mass="0"/>
    <site name="object_com" size="0.001" group="4"/>
    <!-- The point the thesis tracked and drove (its single marker's centre; Table 5.3): kept as a site.
         Marker board: 4 ArUco DICT_4X4_50 markers, printed black square 12 mm (site user =
         "id size_mm"), each on a white label 8/6 of its side (one module of quiet zone), camera-facing side,
         placed so that one is in full view for (nearly) every pose in the workspace (COM within 20 mm of O, any
         yaw, 0-30 deg inclination) although the passive fingertip covers the object around O: id 40 at (30, 30) mm, id 41 at (-30, 30) mm, id 42 at (-30, -30) mm, id 43 at (30, -30) mm.
         The tracker fits the object's pose to every visible one. Labels: `vfm make-markers` (models/assets). -->
    <site name="object_marker" pos="0 0.022 0.0019" size="0.001" group="4"/>
    <site name="object_marker_0" pos="0.03 0.03 0.0019" size="0.006 0.006 0.0001" type="box" group="4" user="40 12"/>
    <geom name="object_marker_0" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.03 0.03 0.00192" material="aruco_id40" mass="0"/>
    <site name="object_marker_1" pos="-0.03 0.03 0.0019" size="0.006 0.006 0.0001" type="box" group="4" user="41 12"/>
    <geom name="object_marker_1" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.03 0.03 0.00192" material="aruco_id41" mass="0"/>
    <site name="object_marker_2" pos="-0.03 -0.03 0.0019" size="0.006 0.006 0.0001" type="box" group="4" user="42 12"/>
    <geom name="object_marker_2" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.03 -0.03 0.00192" material="aruco_id42" mass="0"/>
    <site name="object_marker_3" pos="0.03 -0.03 0.0019" size="0.006 0.006 0.0001" type="box" group="4" user="43 12"/>
    <geom name="object_marker_3" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.03 -0.03 0.00192" material="aruco_id43" mass="0"/>
  </body>
</mujoco>
