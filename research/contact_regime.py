"""The pad-object contact regime, checked with MuJoCo's own Python bindings on models/scene.xml
(keyframe `vfm_sim`: gripped at 0.5 N, the ERM at 200 Hz). Over 0.25 s after 0.3 s of settling it
prints the share of steps on which the pad-object normal force is zero, its mean, peak and 1st
percentile, the disk's speed, and how often the contact opens on the step after a sticking step and
after a sliding one (sliding: the friction force within 2 % of mu times the normal force).

    python3 research/contact_regime.py [KEY=VALUE ...]

Keys (each overrides the shipped model): solref=T,Z (pad pair: time constant, damping ratio; or
-K,-B), solimp=D0,D1[,W], ballsolref=T,Z (ball pair), mu=M (pad pair, both sliding rows),
torsional=L (m), condim=N (pad pair: 1 frictionless, 3, 4), impratio=R, cone=0|1 (pyramidal,
elliptic), noslip=N, sleeve_damping=C (N s/m, the sleeve's normal damper), dt=S (timestep).
Findings in docs/reduced-model.md ("The contact regime")."""
import pathlib
import sys

import mujoco
import numpy as np

m = mujoco.MjModel.from_xml_path(str(pathlib.Path(__file__).resolve().parent.parent / 'models' / 'scene.xml'))
pad_pair, ball_pair = m.pair('pad_object').id, m.pair('ball_object').id
for arg in sys.argv[1:]:
    key, _, text = arg.partition('=')
    vals = [float(x) for x in text.split(',')]
    if key == 'solref': m.pair_solref[pad_pair] = vals
    elif key == 'solimp': m.pair_solimp[pad_pair][:len(vals)] = vals
    elif key == 'ballsolref': m.pair_solref[ball_pair] = vals
    elif key == 'mu': m.pair_friction[pad_pair][:2] = vals[0]
    elif key == 'torsional': m.pair_friction[pad_pair][2] = vals[0]
    elif key == 'condim': m.pair_dim[pad_pair] = int(vals[0])
    elif key == 'impratio': m.opt.impratio = vals[0]
    elif key == 'cone': m.opt.cone = int(vals[0])
    elif key == 'noslip': m.opt.noslip_iterations = int(vals[0])
    elif key == 'sleeve_damping': m.actuator_biasprm[m.actuator('vfm_sleeve_preload').id][2] = -vals[0]
    elif key == 'dt': m.opt.timestep = vals[0]
    else: sys.exit(f"unknown key {key!r} (see the docstring)")
d = mujoco.MjData(m)
mujoco.mj_resetDataKeyframe(m, d, m.key('vfm_sim').id)
pad, obj = m.geom('vfm_pad_contact').id, m.geom('object_collision').id
mu = m.pair_friction[pad_pair][0]
wrench = np.zeros(6)


def pad_contact():
    """(normal force, tangential force) of the pad-object contact, or None when it is open."""
    for i in range(d.ncon):
        c = d.contact[i]
        if {c.geom1, c.geom2} == {pad, obj}:
            mujoco.mj_contactForce(m, d, i, wrench)
            return wrench[0], np.hypot(wrench[1], wrench[2])
    return None


dt = m.opt.timestep
for _ in range(int(0.3 / dt)):
    mujoco.mj_step(m, d)
body = m.body('object').id
x0 = d.xpos[body].copy()
n = int(0.25 / dt)
normal = np.zeros(n)
after_stick, after_slide = [], []
previous = None
for i in range(n):
    mujoco.mj_step(m, d)
    now = pad_contact()
    if now is not None:
        normal[i] = now[0]
    if previous is not None and m.pair_dim[pad_pair] > 1:
        sliding = previous[1] >= 0.98 * mu * previous[0]
        (after_slide if sliding else after_stick).append(now is None)
    previous = now
speed = np.linalg.norm(d.xpos[body] - x0) / 0.25 * 1e3
label = ' '.join(sys.argv[1:]) or 'as shipped'
print(f"{label}: force zero on {np.mean(normal <= 1e-9) * 100:.1f} % of steps, mean {normal.mean():.3f} N, "
      f"peak {normal.max():.2f} N, 1st percentile {np.percentile(normal, 1):.3f} N, speed {speed:.1f} mm/s")
if after_stick or after_slide:
    print(f"  opens after {np.mean(after_stick) * 100 if after_stick else 0:.1f} % of sticking steps ({len(after_stick)}) "
          f"and {np.mean(after_slide) * 100 if after_slide else 0:.1f} % of sliding steps ({len(after_slide)})")
