<!-- The passive finger on the 2F-85's -x fingertip: a roller-ball transfer unit facing the VFM pad.
     The ball rolls, so its contact is modelled frictionless (condim 1; a frictional ball chatters). -->
<mujoco>
  <body name="passive_mount" pos="0.0249 0 0.030" euler="0 90 0" childclass="vfm">
    <geom class="vfm_visual" type="cylinder" size="0.005 0.0032" pos="0 0 0.0032" material="vfm_housing"/>
    <geom name="passive_ball" class="vfm_contact" type="sphere" size="0.0025" pos="0 0 0.0065" material="vfm_metal"/>
  </body>
</mujoco>
