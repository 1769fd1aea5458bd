"""The pad-object contact regime, checked with MuJoCo's own Python bindings on models/scene.xml (keyframe
`vfm_sim`: gripped at 0.5 N, the ERM at 200 Hz): the share of steps on which the pad-object normal
force is zero, its mean, peak and minimum, and the disk's speed, for a contact time constant (the
pair's solref) and a timestep. `python3 research/contact_regime.py SOLREF_S [TIMESTEP_S]`.
Findings in docs/reduced-model.md ("The contact regime")."""
import pathlib
import sys, mujoco, numpy as np
m = mujoco.MjModel.from_xml_path(str(pathlib.Path(__file__).resolve().parent.parent / 'models' / 'scene.xml'))
pair = m.pair('pad_object').id
tau = float(sys.argv[1]); dt = float(sys.argv[2]) if len(sys.argv) > 2 else m.opt.timestep
m.pair_solref[pair] = [tau, 1.0]
m.opt.timestep = dt
d = mujoco.MjData(m)
mujoco.mj_resetDataKeyframe(m, d, m.key('vfm_sim').id)
pad, obj = m.geom('vfm_pad_contact').id, m.geom('object_collision').id
f = np.zeros(6)
def normal():
    tot = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        if (c.geom1 == pad and c.geom2 == obj) or (c.geom1 == obj and c.geom2 == pad):
            mujoco.mj_contactForce(m, d, i, f); tot += f[0]
    return tot
settle = int(0.3 / dt); n = int(0.25 / dt)
for _ in range(settle): mujoco.mj_step(m, d)
bid = m.body('object').id if 'object' in [m.body(i).name for i in range(m.nbody)] else None
x0 = d.xpos[bid].copy() if bid is not None else None
forces = np.empty(n)
for i in range(n):
    mujoco.mj_step(m, d); forces[i] = normal()
x1 = d.xpos[bid].copy() if bid is not None else None
v = np.linalg.norm(x1 - x0) / 0.25 * 1e3 if bid is not None else float('nan')
print(f"solref {tau:g} dt {dt:g}: lifted {np.mean(forces <= 1e-9)*100:.1f} %, mean {forces.mean():.3f} N, peak {forces.max():.2f} N, min {forces.min():.3f} N, speed {v:.1f} mm/s")
