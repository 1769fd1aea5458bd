<!-- Robotiq 2F-85 adaptive gripper: body tree only (included at the Gen3 flange).
     Each finger is a parallelogram four-bar: the driver (outer knuckle) and the spring link (inner
     knuckle) pivot on the base, the follower (fingertip) hangs on the driver, and the loop is closed by
     joint equalities (2f85_actuators.xml: a parallelogram's follower and spring link turn by the
     driver's angle). Numbers (Robotiq's public data sheet):
     85 mm stroke, driver 0..0.8 rad, pads 22 x 6.35 x 37.5 mm. Link length 57.1 mm and the 40.1 deg
     rest angle are chosen so that 0.8 rad of driver travel closes the pads by exactly 85 mm.
     Frame: z = approach (out of the flange), x = closing axis; the VFM sits on the +x finger, the
     passive roller-ball finger on the -x finger. -->
<mujoco>
  <body name="gripper_base" childclass="gripper" gravcomp="1">
    <inertial pos="0 0 0.03" mass="0.636" diaginertia="0.0009 0.0009 0.0005"/>
    <geom class="gripper_visual" type="cylinder" size="0.0375 0.03" pos="0 0 0.03"/>
    <geom class="gripper_visual" type="box" size="0.042 0.016 0.012" pos="0 0 0.052"/>
    <site name="gripper_center" pos="0 0 0.14" size="0.003" group="4"/>

    <!-- +x finger: carries the VFM -->
    <body name="right_driver" pos="0.0306 0 0.0549" euler="0 40.1 0">
      <inertial pos="0 0 0.028" mass="0.012" diaginertia="4e-6 4e-6 4e-7"/>
      <joint name="right_driver" class="gripper_driver" axis="0 -1 0"/>
      <geom class="gripper_visual" type="capsule" size="0.006" fromto="0 0 0 0 0 0.0571"/>
      <body name="right_follower" pos="0 0 0.0571" euler="0 -40.1 0">
        <inertial pos="-0.015 0 0.02" mass="0.02" diaginertia="4e-6 4e-6 2e-6"/>
        <joint name="right_follower" class="gripper_follower" axis="0 1 0"/>
        <geom class="gripper_visual" type="box" size="0.004 0.011 0.02" pos="-0.012 0 0.018"/>
        <geom name="right_pad" class="gripper_visual" type="box" size="0.003175 0.011 0.01875" pos="-0.021725 0 0.02375"/>
        <include file="vfm/vfm_finger.xml"/>
      </body>
    </body>
    <body name="right_spring_link" pos="0.0179 0 0.0609" euler="0 40.1 0">
      <inertial pos="0 0 0.028" mass="0.01" diaginertia="3e-6 3e-6 3e-7"/>
      <joint name="right_spring_link" class="gripper_follower" axis="0 -1 0"/>
      <geom class="gripper_visual" type="capsule" size="0.005" fromto="0 0 0 0 0 0.0571"/>
    </body>

    <!-- -x finger: carries the passive roller ball (mirror image) -->
    <body name="left_driver" pos="-0.0306 0 0.0549" euler="0 -40.1 0">
      <inertial pos="0 0 0.028" mass="0.012" diaginertia="4e-6 4e-6 4e-7"/>
      <joint name="left_driver" class="gripper_driver" axis="0 1 0"/>
      <geom class="gripper_visual" type="capsule" size="0.006" fromto="0 0 0 0 0 0.0571"/>
      <body name="left_follower" pos="0 0 0.0571" euler="0 40.1 0">
        <inertial pos="0.015 0 0.02" mass="0.02" diaginertia="4e-6 4e-6 2e-6"/>
        <joint name="left_follower" class="gripper_follower" axis="0 -1 0"/>
        <geom class="gripper_visual" type="box" size="0.004 0.011 0.02" pos="0.012 0 0.018"/>
        <geom name="left_pad" class="gripper_visual" type="box" size="0.003175 0.011 0.01875" pos="0.021725 0 0.02375"/>
        <include file="vfm/passive_finger.xml"/>
      </body>
    </body>
    <body name="left_spring_link" pos="-0.0179 0 0.0609" euler="0 -40.1 0">
      <inertial pos="0 0 0.028" mass="0.01" diaginertia="3e-6 3e-6 3e-7"/>
      <joint name="left_spring_link" class="gripper_follower" axis="0 1 0"/>
      <geom class="gripper_visual" type="capsule" size="0.005" fromto="0 0 0 0 0 0.0571"/>
    </body>

    <!-- The grasped object's planar joints live in the palm frame, aligned with the VFM's frame O
         (x = approach, z = pad normal towards the object = -x of the palm). -->
    <body name="object_frame" pos="0 0 0.1419" euler="0 -90 0">
      <include file="grasped/object.xml"/>
    </body>
  </body>
</mujoco>
