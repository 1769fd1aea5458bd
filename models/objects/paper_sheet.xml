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
    <!-- ArUco marker, 20 mm printed size, on the camera-facing side; textured by the camera pipeline -->
    <site name="object_marker" pos="0.0 0.025 2.5e-05" size="0.01 0.01 0.0001" type="box" group="4"/>
    <geom name="object_marker" class="object_marker" size="0.01 0.01 0.00002" pos="0.0 0.025 4.5e-05" mass="0"/>
  </body>
</mujoco>
