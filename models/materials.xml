<mujoco>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.8" rgb2="0.74 0.74 0.72" width="256" height="256"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0"/>
    <material name="pedestal" rgba="0.35 0.35 0.38 1"/>
    <material name="vfm_housing" rgba="0.15 0.35 0.75 1"/>
    <material name="vfm_shaft" rgba="0.95 0.95 0.95 1"/>
    <material name="vfm_sleeve" rgba="0.1 0.1 0.1 1"/>
    <material name="vfm_metal" rgba="0.7 0.7 0.72 1"/>
    <material name="vfm_erm_mass" rgba="0.85 0.65 0.2 1"/>
    <material name="pla" rgba="0.95 0.55 0.15 1"/>
    <material name="steel" rgba="0.72 0.74 0.78 1" specular="0.8" shininess="0.8"/>
    <material name="pvc" rgba="0.2 0.45 0.8 1"/>
    <material name="paper" rgba="0.97 0.97 0.95 1"/>
    <material name="paperboard" rgba="0.85 0.8 0.7 1"/>
    <material name="cardboard" rgba="0.7 0.55 0.35 1"/>
    <material name="marker_plain" rgba="1 1 1 1"/>
    <!-- ArUco DICT_4X4_50 labels (marker + one white module of quiet zone), written by `vfm make-markers`.
         Matte: a specular highlight on a printed label would wash out the code. -->
    <texture name="aruco_id0" type="2d" file="assets/aruco_4x4_50_id0.png"/>
    <material name="aruco_id0" texture="aruco_id0" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id1" type="2d" file="assets/aruco_4x4_50_id1.png"/>
    <material name="aruco_id1" texture="aruco_id1" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id2" type="2d" file="assets/aruco_4x4_50_id2.png"/>
    <material name="aruco_id2" texture="aruco_id2" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id3" type="2d" file="assets/aruco_4x4_50_id3.png"/>
    <material name="aruco_id3" texture="aruco_id3" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id4" type="2d" file="assets/aruco_4x4_50_id4.png"/>
    <material name="aruco_id4" texture="aruco_id4" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id5" type="2d" file="assets/aruco_4x4_50_id5.png"/>
    <material name="aruco_id5" texture="aruco_id5" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id6" type="2d" file="assets/aruco_4x4_50_id6.png"/>
    <material name="aruco_id6" texture="aruco_id6" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id7" type="2d" file="assets/aruco_4x4_50_id7.png"/>
    <material name="aruco_id7" texture="aruco_id7" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id9" type="2d" file="assets/aruco_4x4_50_id9.png"/>
    <material name="aruco_id9" texture="aruco_id9" specular="0" shininess="0" reflectance="0"/>
    <material name="marker_plate" rgba="0.9 0.9 0.9 1" specular="0"/>
  </asset>
</mujoco>
