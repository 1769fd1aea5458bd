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
    <!-- ArUco marker, 20 mm printed size, on the camera-facing side; textured by the camera pipeline -->
    <site name="object_marker" pos="0.0 0.024 0.001" size="0.01 0.01 0.0001" type="box" group="4"/>
    <geom name="object_marker" class="object_marker" size="0.01 0.01 0.00002" pos="0.0 0.024 0.00102" mass="0"/>
  </body>
</mujoco>
