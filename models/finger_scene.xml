<!-- Finger-only scene: the VFM and the passive finger on fixed fixtures with a grasped object, no arm and
     no gripper. For benchmarks and fast studies; the physics of the pad, ERM and object is the full
     rig's (same files). The passive fixture slides open along the closing axis to fit the object's thickness. -->
<mujoco model="vfm_finger">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="2e-5" integrator="implicitfast" cone="elliptic" impratio="100"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024" offsamples="4"/>
  </visual>
  <include file="defaults.xml"/>
  <include file="materials.xml"/>
  <worldbody>
    <light name="key" pos="0 0 1" dir="0 0 -1"/>
    <!-- fixture frame = a 2F-85 follower's frame with the closing axis vertical (VFM pad facing up) -->
    <body name="right_follower" pos="0 0 0.1" euler="0 90 0">
      <include file="vfm/vfm_finger.xml"/>
    </body>
    <body name="passive_fixture" pos="0 0 0.1" euler="0 90 0">
      <joint name="passive_opening" type="slide" axis="-1 0 0" range="0 0.1" armature="0.01" damping="5"/>
      <body name="left_follower" pos="-0.0678 0 0">
        <include file="vfm/passive_finger.xml"/>
      </body>
    </body>
    <body name="object_frame" pos="0.03 0 0.1339">
      <include file="grasped/object.xml"/>
    </body>
  </worldbody>
  <actuator>
    <position name="passive_opening" joint="passive_opening" kp="2e4" kv="100" ctrlrange="0 0.1"/>
  </actuator>
  <include file="vfm/vfm_actuators.xml"/>
  <include file="grasped/object_contacts.xml"/>
  <include file="grasped/finger_scene_key.xml"/>
</mujoco>
