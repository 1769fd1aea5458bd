<!-- 2F-85 closure and drive. The position command is Robotiq's 0..255 (0 open, 255 closed) mapped
     linearly onto the driver's 0..0.8 rad; gain = kp * 0.8 / 255 with kp = 50 N m/rad, so the finger is
     far stiffer than the VFM's sleeve (grip force comes from the sleeve, not from servo error). -->
<mujoco>
  <equality>
    <connect name="right_four_bar" body1="right_spring_link" body2="right_follower" anchor="0 0 0.0571" solref="0.0005 1"/>
    <connect name="left_four_bar" body1="left_spring_link" body2="left_follower" anchor="0 0 0.0571" solref="0.0005 1"/>
    <joint name="fingers_mirror" joint1="left_driver" joint2="right_driver" polycoef="0 1 0 0 0" solref="0.0005 1"/>
  </equality>
  <actuator>
    <general name="gripper" joint="right_driver" ctrlrange="0 255" forcerange="-15 15"
             gainprm="0.156863" biastype="affine" biasprm="0 -50 -0.5"/>
  </actuator>
</mujoco>
