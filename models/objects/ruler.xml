<!-- Table 5.3: stainless steel ruler 0.2 mm, 10.43 g. 300 x 22 mm assumed (a 30 cm ruler; steel at that mass and thickness).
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
    <inertial pos="0 0 0" mass="0.01043" diaginertia="4.207114333e-07 7.822503477e-05 7.864567667e-05"/>
    <geom name="object_visual" type="box" size="0.15 0.011 0.0001" material="steel" mass="0"/>
    <geom name="object_collision" class="object_collision" type="box" size="0.15 0.011 0.0001" mass="0"/>
    <site name="object_com" size="0.001" group="4"/>
    <!-- The point the thesis tracked and drove (its single marker's centre; Table 5.3): kept as a site.
         Marker board: 4 ArUco DICT_4X4_50 markers, printed black square 16 mm (site user =
         "id size_mm"), each on a white label 8/6 of its side (one module of quiet zone), camera-facing side,
         placed so that one is in full view for (nearly) every pose in the workspace (COM within 20 mm of O, any
         yaw, 0-30 deg inclination) although the passive fingertip covers the object around O: id 24 at (40, 0) mm, id 25 at (-40, 0) mm, id 26 at (62, 0) mm, id 27 at (-62, 0) mm.
         The tracker fits the object's pose to every visible one. Labels: `vfm make-markers` (models/assets). -->
    <site name="object_marker" pos="0.03 0 0.0001" size="0.001" group="4"/>
    <site name="object_marker_0" pos="0.04 0 0.0001" size="0.008 0.008 0.0001" type="box" group="4" user="24 16"/>
    <geom name="object_marker_0" class="object_marker" size="0.010667 0.010667 0.00002" pos="0.04 0 0.00012" material="aruco_id24" mass="0"/>
    <site name="object_marker_1" pos="-0.04 0 0.0001" size="0.008 0.008 0.0001" type="box" group="4" user="25 16"/>
    <geom name="object_marker_1" class="object_marker" size="0.010667 0.010667 0.00002" pos="-0.04 0 0.00012" material="aruco_id25" mass="0"/>
    <site name="object_marker_2" pos="0.062 0 0.0001" size="0.008 0.008 0.0001" type="box" group="4" user="26 16"/>
    <geom name="object_marker_2" class="object_marker" size="0.010667 0.010667 0.00002" pos="0.062 0 0.00012" material="aruco_id26" mass="0"/>
    <site name="object_marker_3" pos="-0.062 0 0.0001" size="0.008 0.008 0.0001" type="box" group="4" user="27 16"/>
    <geom name="object_marker_3" class="object_marker" size="0.010667 0.010667 0.00002" pos="-0.062 0 0.00012" material="aruco_id27" mass="0"/>
  </body>
</mujoco>
