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
    <texture name="aruco_id9" type="2d" file="assets/aruco_4x4_50_id9.png"/>
    <material name="aruco_id9" texture="aruco_id9" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id10" type="2d" file="assets/aruco_4x4_50_id10.png"/>
    <material name="aruco_id10" texture="aruco_id10" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id11" type="2d" file="assets/aruco_4x4_50_id11.png"/>
    <material name="aruco_id11" texture="aruco_id11" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id12" type="2d" file="assets/aruco_4x4_50_id12.png"/>
    <material name="aruco_id12" texture="aruco_id12" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id13" type="2d" file="assets/aruco_4x4_50_id13.png"/>
    <material name="aruco_id13" texture="aruco_id13" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id14" type="2d" file="assets/aruco_4x4_50_id14.png"/>
    <material name="aruco_id14" texture="aruco_id14" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id15" type="2d" file="assets/aruco_4x4_50_id15.png"/>
    <material name="aruco_id15" texture="aruco_id15" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id16" type="2d" file="assets/aruco_4x4_50_id16.png"/>
    <material name="aruco_id16" texture="aruco_id16" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id17" type="2d" file="assets/aruco_4x4_50_id17.png"/>
    <material name="aruco_id17" texture="aruco_id17" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id18" type="2d" file="assets/aruco_4x4_50_id18.png"/>
    <material name="aruco_id18" texture="aruco_id18" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id19" type="2d" file="assets/aruco_4x4_50_id19.png"/>
    <material name="aruco_id19" texture="aruco_id19" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id20" type="2d" file="assets/aruco_4x4_50_id20.png"/>
    <material name="aruco_id20" texture="aruco_id20" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id21" type="2d" file="assets/aruco_4x4_50_id21.png"/>
    <material name="aruco_id21" texture="aruco_id21" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id22" type="2d" file="assets/aruco_4x4_50_id22.png"/>
    <material name="aruco_id22" texture="aruco_id22" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id23" type="2d" file="assets/aruco_4x4_50_id23.png"/>
    <material name="aruco_id23" texture="aruco_id23" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id24" type="2d" file="assets/aruco_4x4_50_id24.png"/>
    <material name="aruco_id24" texture="aruco_id24" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id25" type="2d" file="assets/aruco_4x4_50_id25.png"/>
    <material name="aruco_id25" texture="aruco_id25" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id26" type="2d" file="assets/aruco_4x4_50_id26.png"/>
    <material name="aruco_id26" texture="aruco_id26" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id27" type="2d" file="assets/aruco_4x4_50_id27.png"/>
    <material name="aruco_id27" texture="aruco_id27" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id28" type="2d" file="assets/aruco_4x4_50_id28.png"/>
    <material name="aruco_id28" texture="aruco_id28" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id29" type="2d" file="assets/aruco_4x4_50_id29.png"/>
    <material name="aruco_id29" texture="aruco_id29" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id30" type="2d" file="assets/aruco_4x4_50_id30.png"/>
    <material name="aruco_id30" texture="aruco_id30" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id31" type="2d" file="assets/aruco_4x4_50_id31.png"/>
    <material name="aruco_id31" texture="aruco_id31" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id32" type="2d" file="assets/aruco_4x4_50_id32.png"/>
    <material name="aruco_id32" texture="aruco_id32" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id33" type="2d" file="assets/aruco_4x4_50_id33.png"/>
    <material name="aruco_id33" texture="aruco_id33" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id34" type="2d" file="assets/aruco_4x4_50_id34.png"/>
    <material name="aruco_id34" texture="aruco_id34" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id35" type="2d" file="assets/aruco_4x4_50_id35.png"/>
    <material name="aruco_id35" texture="aruco_id35" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id36" type="2d" file="assets/aruco_4x4_50_id36.png"/>
    <material name="aruco_id36" texture="aruco_id36" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id37" type="2d" file="assets/aruco_4x4_50_id37.png"/>
    <material name="aruco_id37" texture="aruco_id37" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id38" type="2d" file="assets/aruco_4x4_50_id38.png"/>
    <material name="aruco_id38" texture="aruco_id38" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id39" type="2d" file="assets/aruco_4x4_50_id39.png"/>
    <material name="aruco_id39" texture="aruco_id39" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id40" type="2d" file="assets/aruco_4x4_50_id40.png"/>
    <material name="aruco_id40" texture="aruco_id40" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id41" type="2d" file="assets/aruco_4x4_50_id41.png"/>
    <material name="aruco_id41" texture="aruco_id41" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id42" type="2d" file="assets/aruco_4x4_50_id42.png"/>
    <material name="aruco_id42" texture="aruco_id42" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_id43" type="2d" file="assets/aruco_4x4_50_id43.png"/>
    <material name="aruco_id43" texture="aruco_id43" specular="0" shininess="0" reflectance="0"/>
    <material name="marker_plate" rgba="0.9 0.9 0.9 1" specular="0"/>
  </asset>
</mujoco>
