<!-- VFM actuators and couplings. -->
<mujoco>
  <equality>
    <!-- bevel gear: shaft angle = motor angle / 2 -->
    <joint name="vfm_bevel_gear" joint1="vfm_steer" joint2="vfm_steer_motor" polycoef="0 0.5 0 0 0" solref="0.0005 1"/>
    <!-- the sleeve tip stays with the base while the shaft turns: twist = -θ. As stiff as MuJoCo allows
         (time constant twice the timestep, impedance 0.9999): the tip's inertia is ~1e-10 kg m², and a
         softer hold lets the pad's torsional friction spin the tip with the object (CHANGELOG) -->
    <joint name="vfm_sleeve_fixed_to_base" joint1="vfm_sleeve_twist" joint2="vfm_steer" polycoef="0 -1 0 0 0" solref="4e-5 1" solimp="0.9999 0.9999 0.001"/>
  </equality>
  <actuator>
    <!-- steering: the firmware's PI loop on the motor encoder, seen by the twin as a position servo on the
         motor (ctrl = motor angle = 2 theta); torque limit of a micro gear-motor -->
    <position name="vfm_steer_motor" joint="vfm_steer_motor" kp="0.05" kv="0.002" forcerange="-0.02 0.02"/>
    <!-- ERM: velocity servo (ctrl = omega in rad/s, sign = spin) behind a first-order spin-up, tau 40 ms
         (Pololu 10 mm ERMs reach speed in 30-50 ms) -->
    <general name="vfm_erm" joint="vfm_erm" dyntype="filter" dynprm="0.04" gainprm="1e-5" biastype="affine" biasprm="0 0 -1e-5"
             ctrlrange="-2500 2500"/>
    <!-- the sleeve's normal compliance as a spring whose rest offset is the ctrl (m): 0 with the gripper
         setting the grip, positive to preload the pad by a set force (--grip-n). Stiffness k = 1000 N/m
         and damping c = 0.3 N s/m (gainprm = k, biasprm = 0 -k -c), as vfm/params.json (mechanism:
         sleeve_normal_stiffness_n_m, sleeve_normal_damping_n_s_m) ships them -->
    <general name="vfm_sleeve_preload" joint="vfm_pad_zeta" ctrlrange="-0.005 0.005" gainprm="1000" biastype="affine" biasprm="0 -1000 -0.3"/>
  </actuator>
  <sensor>
    <jointpos name="vfm_steer" joint="vfm_steer"/>
    <jointvel name="vfm_erm_speed" joint="vfm_erm"/>
    <actuatorfrc name="vfm_sleeve_force" actuator="vfm_sleeve_preload"/>
  </sensor>
</mujoco>
