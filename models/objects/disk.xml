<!-- thesis §5.3: PLA disk 14.84 g, 2 mm. Diameter 87.2 mm assumed: a solid disk of PLA (1.24 g/cm3) of that mass and thickness.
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
    <inertial pos="0 0 0" mass="0.01484" diaginertia="7.057508267e-06 7.057508267e-06 1.410512320e-05"/>
    <geom name="object_visual" type="cylinder" size="0.0436 0.001" material="pla" mass="0"/>
    <geom name="object_collision" class="object_collision" type="box" size="0.0303 0.0303 0.001" mass="0"/>
    <site name="object_com" size="0.001" group="4"/>
    <!-- The point the thesis tracked and drove (its single marker's centre; Table 5.3): kept as a site.
         Marker board: 10 ArUco DICT_4X4_50 markers, printed black square 12 mm (site user =
         "id size_mm"), each on a white label 8/6 of its side (one module of quiet zone), camera-facing side,
         placed so that one is in full view for (nearly) every pose in the workspace (COM within 20 mm of O, any
         yaw, 0-30 deg inclination) although the passive fingertip covers the object around O: id 10 at (33, 0) mm, id 11 at (26.698, 19.397) mm, id 12 at (10.198, 31.385) mm, id 13 at (-10.198, 31.385) mm, id 14 at (-26.698, 19.397) mm, id 15 at (-33, 0) mm, id 16 at (-26.698, -19.397) mm, id 17 at (-10.198, -31.385) mm, id 18 at (10.198, -31.385) mm, id 19 at (26.698, -19.397) mm.
         The tracker fits the object's pose to every visible one. Labels: `vfm make-markers` (models/assets). -->
    <site name="object_marker" pos="0 0.024 0.001" size="0.001" group="4"/>
    <site name="object_marker_0" pos="0.033 0 0.001" size="0.006 0.006 0.0001" type="box" group="4" user="10 12"/>
    <geom name="object_marker_0" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.033 0 0.00102" material="aruco_id10" mass="0"/>
    <site name="object_marker_1" pos="0.026698 0.019397 0.001" euler="0 0 36" size="0.006 0.006 0.0001" type="box" group="4" user="11 12"/>
    <geom name="object_marker_1" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.026698 0.019397 0.00102" euler="0 0 36" material="aruco_id11" mass="0"/>
    <site name="object_marker_2" pos="0.010198 0.031385 0.001" euler="0 0 72" size="0.006 0.006 0.0001" type="box" group="4" user="12 12"/>
    <geom name="object_marker_2" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.010198 0.031385 0.00102" euler="0 0 72" material="aruco_id12" mass="0"/>
    <site name="object_marker_3" pos="-0.010198 0.031385 0.001" euler="0 0 108" size="0.006 0.006 0.0001" type="box" group="4" user="13 12"/>
    <geom name="object_marker_3" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.010198 0.031385 0.00102" euler="0 0 108" material="aruco_id13" mass="0"/>
    <site name="object_marker_4" pos="-0.026698 0.019397 0.001" euler="0 0 144" size="0.006 0.006 0.0001" type="box" group="4" user="14 12"/>
    <geom name="object_marker_4" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.026698 0.019397 0.00102" euler="0 0 144" material="aruco_id14" mass="0"/>
    <site name="object_marker_5" pos="-0.033 0 0.001" euler="0 0 180" size="0.006 0.006 0.0001" type="box" group="4" user="15 12"/>
    <geom name="object_marker_5" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.033 0 0.00102" euler="0 0 180" material="aruco_id15" mass="0"/>
    <site name="object_marker_6" pos="-0.026698 -0.019397 0.001" euler="0 0 216" size="0.006 0.006 0.0001" type="box" group="4" user="16 12"/>
    <geom name="object_marker_6" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.026698 -0.019397 0.00102" euler="0 0 216" material="aruco_id16" mass="0"/>
    <site name="object_marker_7" pos="-0.010198 -0.031385 0.001" euler="0 0 252" size="0.006 0.006 0.0001" type="box" group="4" user="17 12"/>
    <geom name="object_marker_7" class="object_marker" size="0.008000 0.008000 0.00002" pos="-0.010198 -0.031385 0.00102" euler="0 0 252" material="aruco_id17" mass="0"/>
    <site name="object_marker_8" pos="0.010198 -0.031385 0.001" euler="0 0 288" size="0.006 0.006 0.0001" type="box" group="4" user="18 12"/>
    <geom name="object_marker_8" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.010198 -0.031385 0.00102" euler="0 0 288" material="aruco_id18" mass="0"/>
    <site name="object_marker_9" pos="0.026698 -0.019397 0.001" euler="0 0 324" size="0.006 0.006 0.0001" type="box" group="4" user="19 12"/>
    <geom name="object_marker_9" class="object_marker" size="0.008000 0.008000 0.00002" pos="0.026698 -0.019397 0.00102" euler="0 0 324" material="aruco_id19" mass="0"/>
  </body>
</mujoco>
