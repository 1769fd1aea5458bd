<!-- Gen3 joint position servos. Gains: stiff enough that the arm holds the commanded inclination within
     0.1 deg under the gripper's load; efforts from Kinova's limits (39 N m joints 1-4, 9 N m joints 5-7). -->
<mujoco>
  <actuator>
    <position name="joint_1" joint="joint_1" class="gen3_large"/>
    <position name="joint_2" joint="joint_2" class="gen3_large" ctrlrange="-2.41 2.41"/>
    <position name="joint_3" joint="joint_3" class="gen3_large"/>
    <position name="joint_4" joint="joint_4" class="gen3_large" ctrlrange="-2.66 2.66"/>
    <position name="joint_5" joint="joint_5" class="gen3_small"/>
    <position name="joint_6" joint="joint_6" class="gen3_small" ctrlrange="-2.23 2.23"/>
    <position name="joint_7" joint="joint_7" class="gen3_small"/>
  </actuator>
</mujoco>
