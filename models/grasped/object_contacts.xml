<!-- The pad's and the ball's contact pairs with the grasped object (disk), generated from
     vfm/params.json (objects.disk): the twin writes them for the object it grasps, and a test
     keeps the shipped models/grasped/object_contacts.xml equal to the shipped object's. -->
<mujoco>
  <contact>
    <pair name="pad_object" geom1="vfm_pad_contact" geom2="object_collision" condim="4"
          friction="0.6 0.6 0.004 0 0" solref="1e-4 1" solimp="0.99 0.99 0.001"/>
    <pair name="ball_object" geom1="passive_ball" geom2="object_collision" condim="1"
          solref="1e-4 1" solimp="0.99 0.99 0.001"/>
  </contact>
</mujoco>
