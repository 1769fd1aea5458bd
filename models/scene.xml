<!-- The full VFM rig: Kinova Gen3 -> Robotiq 2F-85 -> VFM finger + passive roller-ball finger, a grasped
     thin object and the overhead camera. Opens as it is in MuJoCo's tools with the disk grasped
     (grasped/); keyframe `vfm_sim` is `vfm sim`'s start (gripped at 0.5 N, the ERM commanded to 200 Hz
     ccw at θ = 0). The twin writes the chosen object's grasped/ files at run time
     (crates/twin/src/scene.rs). -->
<mujoco model="vfm_rig">
  <compiler angle="degree" autolimits="true"/>
  <!-- Stick-slip needs stiff pad contacts and dt <= 2e-5 s (softer or coarser gives x3-x10 wrong drift
       speeds and even the wrong sign). Elliptic cones with impratio 100 hold the object without creep. -->
  <option timestep="2e-5" integrator="implicitfast" cone="elliptic" impratio="100"/>
  <!-- Viewers open on the grasp (frame O): the free camera looks at `center` from 1.5 x `extent`.
       znear/zfar are scaled with the smaller extent so the clip planes stay at 0.0197 / 98.7 m, the
       depth range the overhead camera's frames were made with. -->
  <statistic center="0.565 -0.025 0.652" extent="0.2"/>
  <visual>
    <map znear="0.09868" zfar="493.4"/>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024" offsamples="4"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.3 0.3 0.3" specular="0.1 0.1 0.1"/>
  </visual>
  <include file="defaults.xml"/>
  <include file="materials.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.05" material="floor"/>
    <light name="key" pos="0.6 -0.4 1.8" dir="-0.3 0.2 -1" directional="false" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <geom name="pedestal" class="scene_visual" type="cylinder" size="0.08 0.2" pos="0 0 0.2" material="pedestal"/>
    <body name="arm_mount" pos="0 0 0.4">
      <include file="kinova_gen3/gen3.xml"/>
    </body>
    <!-- Overhead webcam (thesis §5.1): 640x480, looking straight down on the grasp from 0.3 m above
         frame O in the level pose (O is at about 0.552 -0.025 0.620), so a 20 mm marker spans ~40 px;
         fovy of a typical USB webcam (~43 deg vertical). Its pose is fixed in the world, so inclining
         the arm tilts the object away from the image plane as on the real rig. The camera pipeline
         never uses this pose: frame O comes from the reference marker. -->
    <camera name="overhead" pos="0.552 -0.025 0.92" xyaxes="0 -1 0 1 0 0" fovy="43"/>
  </worldbody>
  <include file="kinova_gen3/gen3_actuators.xml"/>
  <include file="robotiq_2f85/2f85_actuators.xml"/>
  <include file="vfm/vfm_actuators.xml"/>
  <include file="grasped/object_contacts.xml"/>
  <include file="grasped/scene_key.xml"/>
</mujoco>
