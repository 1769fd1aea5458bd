<!-- Kinova Gen3 7-DoF arm: body tree only (included inside <worldbody> by scene.xml).
     Kinematics, limits, masses and inertias mirror gen3.urdf, the one source of truth; a test compares
     the two. Geometry is simple capsules (visual only: no arm collisions matter for the VFM).
     gravcomp="1": Kinova's low-level controller compensates the arm's own weight, as the real arm does. -->
<mujoco>
  <body name="base_link" childclass="gen3" gravcomp="1">
    <inertial pos="-0.000648 -0.000166 0.084487" mass="1.697" diaginertia="0.004622 0.004495 0.002079"/>
    <geom class="gen3_visual" type="cylinder" size="0.045 0.078" pos="0 0 0.078"/>
    <body name="shoulder_link" pos="0 0 0.15643" euler="180 0 0" gravcomp="1">
      <inertial pos="-2.3e-05 -0.010364 -0.07336" mass="1.3773" diaginertia="0.00457 0.004831 0.001409"/>
      <joint name="joint_1" class="gen3_large"/>
      <geom class="gen3_visual" type="capsule" size="0.045" fromto="0 0 0 0 0 -0.12"/>
      <body name="half_arm_1_link" pos="0 0.005375 -0.12838" euler="90 0 0" gravcomp="1">
        <inertial pos="-4.4e-05 -0.09958 -0.013278" mass="1.1636" diaginertia="0.011088 0.001072 0.011255"/>
        <joint name="joint_2" class="gen3_large" range="-138.08 138.08"/>
        <geom class="gen3_visual" type="capsule" size="0.042" fromto="0 0 0 0 -0.20 0"/>
        <body name="half_arm_2_link" pos="0 -0.21038 -0.006375" euler="-90 0 0" gravcomp="1">
          <inertial pos="-4.4e-05 -0.006641 -0.117892" mass="1.1636" diaginertia="0.010932 0.011127 0.001043"/>
          <joint name="joint_3" class="gen3_large"/>
          <geom class="gen3_visual" type="capsule" size="0.042" fromto="0 0 0 0 0 -0.20"/>
          <body name="forearm_link" pos="0 0.006375 -0.21038" euler="90 0 0" gravcomp="1">
            <inertial pos="-1.8e-05 -0.075478 -0.015006" mass="0.9302" diaginertia="0.008147 0.000631 0.008316"/>
            <joint name="joint_4" class="gen3_large" range="-152.41 152.41"/>
            <geom class="gen3_visual" type="capsule" size="0.038" fromto="0 0 0 0 -0.20 0"/>
            <body name="spherical_wrist_1_link" pos="0 -0.20843 -0.006375" euler="-90 0 0" gravcomp="1">
              <inertial pos="1e-06 -0.009432 -0.063883" mass="0.6781" diaginertia="0.001596 0.001607 0.000399"/>
              <joint name="joint_5" class="gen3_small"/>
              <geom class="gen3_visual" type="capsule" size="0.035" fromto="0 0 0 0 0 -0.10"/>
              <body name="spherical_wrist_2_link" pos="0 0.00017505 -0.10593" euler="90 0 0" gravcomp="1">
                <inertial pos="1e-06 -0.045483 -0.00965" mass="0.6781" diaginertia="0.001641 0.00041 0.001641"/>
                <joint name="joint_6" class="gen3_small" range="-127.77 127.77"/>
                <geom class="gen3_visual" type="capsule" size="0.035" fromto="0 0 0 0 -0.10 0"/>
                <body name="bracelet_link" pos="0 -0.10593 -0.00017505" euler="-90 0 0" gravcomp="1">
                  <inertial pos="-0.000281 -0.011402 -0.029798" mass="0.5" diaginertia="0.000587 0.000369 0.000609"/>
                  <joint name="joint_7" class="gen3_small"/>
                  <geom class="gen3_visual" type="cylinder" size="0.04 0.03" pos="0 0 -0.03"/>
                  <!-- The tool flange (URDF end_effector_link): z points out of the wrist. -->
                  <body name="end_effector_link" pos="0 0 -0.061525" euler="180 0 0">
                    <site name="flange" size="0.005" group="4"/>
                    <include file="robotiq_2f85/2f85.xml"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
