<!-- The grasped object as shipped: the disk (thesis §5.3), so scene.xml and finger_scene.xml open as
     they are in MuJoCo's own tools. The twin writes the chosen object's file in its place
     (crates/twin/src/scene.rs); `vfm export-model --object NAME` writes a model for any object. -->
<mujoco>
  <include file="objects/disk.xml"/>
</mujoco>
