<!-- 2F-85 closure and drive. The position command is Robotiq's 0..255 (0 open, 255 closed) mapped
     linearly onto the driver's 0..0.8 rad; gain = kp * 0.8 / 255 with kp = 50 N m/rad, so the finger is
     far stiffer than the VFM's sleeve (grip force comes from the sleeve, not from servo error). -->
<mujoco>
  <equality>
    <!-- Each finger is a parallelogram four-bar (driver and spring link of equal length, parallel),
         so the follower keeps its orientation and both knuckles turn by the driver's angle: one joint
         equality each (follower = driver, spring link = driver), which is the loop's closure exactly,
         in 2 constraint rows a finger instead of a `connect`'s 3 (one of them redundant in a planar
         loop). The pins and the drive that mirrors the fingers are rigid on the real gripper. At
         solref 0.5 ms with the default impedance they were springs that the ERM's 150-250 Hz shook: the
         full scene drifted 4-6 % slower than the finger scene with a fixed mount. Held as stiffly as the
         sleeve tip (time constant twice the timestep, impedance 0.9999; models/CHANGELOG.md). -->
    <joint name="right_four_bar" joint1="right_follower" joint2="right_driver" polycoef="0 1 0 0 0" solref="4e-5 1" solimp="0.9999 0.9999 0.001"/>
    <joint name="right_inner_knuckle" joint1="right_spring_link" joint2="right_driver" polycoef="0 1 0 0 0" solref="4e-5 1" solimp="0.9999 0.9999 0.001"/>
    <joint name="left_four_bar" joint1="left_follower" joint2="left_driver" polycoef="0 1 0 0 0" solref="4e-5 1" solimp="0.9999 0.9999 0.001"/>
    <joint name="left_inner_knuckle" joint1="left_spring_link" joint2="left_driver" polycoef="0 1 0 0 0" solref="4e-5 1" solimp="0.9999 0.9999 0.001"/>
    <joint name="fingers_mirror" joint1="left_driver" joint2="right_driver" polycoef="0 1 0 0 0" solref="4e-5 1" solimp="0.9999 0.9999 0.001"/>
  </equality>
  <actuator>
    <general name="gripper" joint="right_driver" ctrlrange="0 255" forcerange="-15 15"
             gainprm="0.156863" biastype="affine" biasprm="0 -50 -0.5"/>
  </actuator>
</mujoco>
