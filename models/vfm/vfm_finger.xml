<!-- The Vibratory Finger Manipulator (thesis §4.1.1), mounted on the 2F-85's +x fingertip.
     vfm_mount is frame O of the thesis: origin on the shaft axis, z = pad normal towards the object,
     x = the gripper's approach direction. Parameters the thesis does not state (ERM mass and arm,
     suspension stiffnesses and damping) are written here as shipped in vfm/params.json (mechanism),
     which says where each value came from; a test keeps the two equal, and --params overrides them.
     Chain: steering motor (bevel gear 2:1) -> shaft (steering angle theta about z) -> pad on the
     bending plate (xi) and TPU sleeve (eta, zeta) -> ERM rotor (axis eta, eccentric mass in the xi-zeta plane). -->
<mujoco>
  <body name="vfm_mount" pos="-0.0249 0 0.030" euler="0 -90 0" childclass="vfm">
    <site name="vfm_O" pos="0 0 0.009" size="0.002" group="4"/>
    <geom class="vfm_visual" type="box" size="0.008 0.008 0.0025" pos="0 0 0.0025" material="vfm_housing"/>
    <body name="vfm_steer_motor" pos="0 0.006 0.0025">
      <inertial pos="0 0 0" mass="0.004" diaginertia="1e-7 1e-7 1e-7"/>
      <joint name="vfm_steer_motor" type="hinge" axis="0 1 0" armature="2e-5" damping="1e-4"/>
      <geom class="vfm_visual" type="cylinder" size="0.003 0.002" euler="90 0 0" material="vfm_metal"/>
    </body>
    <body name="vfm_shaft" pos="0 0 0.005">
      <inertial pos="0 0 0.001" mass="0.002" diaginertia="2e-8 2e-8 1e-8"/>
      <joint name="vfm_steer" type="hinge" axis="0 0 1" damping="1e-4"/>
      <geom class="vfm_visual" type="cylinder" size="0.004 0.001" pos="0 0 0.001" material="vfm_shaft"/>
      <!-- the thin bending plate: its normal is xi, the direction it routes the ERM's force along -->
      <geom class="vfm_visual" type="box" size="0.0004 0.003 0.0012" pos="0 0 0.0025" material="vfm_shaft"/>
      <site name="vfm_xi" pos="0.004 0 0.001" size="0.0008" group="2" rgba="1 0.2 0.2 1"/>
      <body name="vfm_pad" pos="0 0 0.001">
        <inertial pos="0 0 0" mass="0.003" diaginertia="3e-8 3e-8 3e-8"/>
        <joint name="vfm_pad_xi" type="slide" axis="1 0 0" class="vfm_plate"/>
        <joint name="vfm_pad_eta" type="slide" axis="0 1 0" class="vfm_sleeve_shear"/>
        <joint name="vfm_pad_zeta" type="slide" axis="0 0 1" class="vfm_sleeve_normal"/>
        <!-- TPU sleeve tip: a 3 mm sphere, the only VFM geom that touches the object. The sleeve is
             mounted on the base and the shaft turns inside it (thesis §4.1.1), so the tip does not turn
             with θ: its twist joint is held at -θ by an equality (vfm_actuators.xml). -->
        <body name="vfm_sleeve_tip">
          <inertial pos="0 0 0" mass="0.0002" diaginertia="2e-10 2e-10 2e-10"/>
          <joint name="vfm_sleeve_twist" type="hinge" axis="0 0 1"/>
          <geom name="vfm_pad_contact" class="vfm_contact" type="sphere" size="0.003" pos="0 0 0" material="vfm_sleeve"/>
        </body>
        <body name="vfm_erm_rotor" pos="0 0 -0.001">
          <!-- the eccentric mass: 0.3 g at 0.75 mm from the axis, along xi at zero phase
               (vfm/params.json mechanism: erm_eccentric_mass_kg, erm_arm_m) -->
          <inertial pos="0.00075 0 0" mass="0.0003" diaginertia="1e-11 1e-11 1e-11"/>
          <joint name="vfm_erm" type="hinge" axis="0 1 0" armature="5e-10" damping="1e-10"/>
          <geom class="vfm_visual" type="cylinder" size="0.0012 0.0015" euler="90 0 0" pos="0 0 0" material="vfm_metal"/>
          <geom class="vfm_visual" type="box" size="0.0006 0.0014 0.0004" pos="0.0008 0 0" material="vfm_erm_mass"/>
        </body>
      </body>
    </body>
  </body>
</mujoco>
