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
    <!-- ArUco marker, 16 mm printed size, on the camera-facing side; textured by the camera pipeline -->
    <site name="object_marker" pos="0.0 0.02 0.0003" size="0.008 0.008 0.0001" type="box" group="4"/>
    <geom name="object_marker" class="object_marker" size="0.008 0.008 0.00002" pos="0.0 0.02 0.00031999999999999997" mass="0"/>
  </body>
</mujoco>
