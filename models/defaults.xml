<!-- Angles are in degrees (compiler angle="degree"): joint ranges too; ctrl of hinge servos is in rad.
     Default classes shared by every scene. Visual geoms never collide (group 2); the only contacts are
     the explicit pad-object and ball-object pairs of object_contacts.xml. -->
<mujoco>
  <default>
    <geom contype="0" conaffinity="0"/>
    <default class="scene_visual"><geom group="2"/></default>
    <default class="gen3">
      <default class="gen3_visual"><geom group="2" rgba="0.75 0.75 0.78 1"/></default>
      <default class="gen3_large">
        <joint type="hinge" axis="0 0 1" armature="0.1" damping="2"/>
        <position kp="3000" kv="60" forcerange="-39 39"/>
      </default>
      <default class="gen3_small">
        <joint type="hinge" axis="0 0 1" armature="0.05" damping="1"/>
        <position kp="1000" kv="15" forcerange="-9 9"/>
      </default>
    </default>
    <default class="gripper">
      <default class="gripper_visual"><geom group="2" rgba="0.2 0.2 0.22 1"/></default>
      <default class="gripper_driver"><joint type="hinge" range="0 45.837" armature="0.002" damping="0.05"/></default>
      <default class="gripper_follower"><joint type="hinge" range="-28.65 68.75" armature="1e-5" damping="0.001"/></default>
    </default>
    <default class="vfm">
      <default class="vfm_visual"><geom group="2"/></default>
      <default class="vfm_contact"><geom group="3"/></default>
      <!-- bending plate along xi and sleeve shear along eta: stiffness (N/m) and damping (N s/m) are the
           shipped vfm/params.json (mechanism); a test keeps the two equal, --params overrides them -->
      <default class="vfm_plate"><joint range="-0.001 0.001" stiffness="20000" damping="0.5"/></default>
      <default class="vfm_sleeve_shear"><joint range="-0.001 0.001" stiffness="20000" damping="0.5"/></default>
      <!-- normal compliance of the TPU sleeve: the spring lives in the vfm_sleeve_preload actuator -->
      <default class="vfm_sleeve_normal"><joint range="-0.004 0.004"/></default>
    </default>
    <default class="object">
      <geom group="2"/>
      <default class="object_collision"><geom group="3" rgba="1 0 0 0.2"/></default>
      <default class="object_marker"><geom group="2" type="box" material="marker_plain"/></default>
    </default>
  </default>
</mujoco>
