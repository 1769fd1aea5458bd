"""How far the pad and the disk move and part when MuJoCo's twin "hops" (models/scene.xml, keyframe
`vfm_sim`: 0.5 N, 200 Hz), against the compression of the TPU tip that a Hertz contact would have,
checked with MuJoCo's own Python bindings. `python3 research/contact_gaps.py [hertz]`: with `hertz`,
the pad-object pair's normal is given the tip's Hertz stiffness at the grip (direct solref, critically
damped) while its friction keeps the shipped solref. Findings in docs/reduced-model.md ("The contact
regime")."""
import pathlib
import sys

import mujoco
import numpy as np

m = mujoco.MjModel.from_xml_path(str(pathlib.Path(__file__).resolve().parent.parent / 'models' / 'scene.xml'))
pair = m.pair('pad_object').id
pad, obj = m.geom('vfm_pad_contact').id, m.geom('object_collision').id

# The TPU tip: a sphere of the pad geom's radius on a far stiffer object; Shore 95A TPU
# E ~ 26 MPa, nu ~ 0.45. Load: the grip plus the disk's weight.
radius_m, e_pa, nu, load_n = m.geom_size[pad][0], 26e6, 0.45, 0.65
e_star = e_pa / (1 - nu ** 2)
hertz_m = (9 * load_n ** 2 / (16 * radius_m * e_star ** 2)) ** (1 / 3)
hertz_n_m = 1.5 * load_n / hertz_m
print(f"Hertz: the tip compressed {hertz_m * 1e6:.0f} um at {load_n} N, stiffness {hertz_n_m:.3g} N/m")

if len(sys.argv) > 1 and sys.argv[1] == 'hertz':
    # MuJoCo's static stiffness is m_eff * K * d / (1 - d) (impedance d); m_eff: pad and disk in series
    d_imp = m.pair_solimp[pair][1]
    m_pad = sum(m.body(b).mass[0] for b in ('vfm_pad', 'vfm_sleeve_tip', 'vfm_erm_rotor'))
    m_obj = m.body('object').mass[0]
    m_eff = m_pad * m_obj / (m_pad + m_obj)
    k = hertz_n_m * (1 - d_imp) / (d_imp * m_eff)
    m.pair_solreffriction[pair] = m.pair_solref[pair].copy()
    m.pair_solref[pair] = [-k, -2 * np.sqrt(k)]
    print(f"pad contact: direct solref {m.pair_solref[pair]}, friction solref {m.pair_solreffriction[pair]}")

d = mujoco.MjData(m)
mujoco.mj_resetDataKeyframe(m, d, m.key('vfm_sim').id)
force = np.zeros(6)


def pad_contact():
    """Normal force (N) and signed distance (m, negative: compressed) of the pad-object contact."""
    total = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        if {c.geom1, c.geom2} == {pad, obj}:
            mujoco.mj_contactForce(m, d, i, force)
            total += force[0]
    return total, mujoco.mj_geomDistance(m, d, pad, obj, 1e-3, None)


for _ in range(int(0.3 / m.opt.timestep)):
    mujoco.mj_step(m, d)
zeta = m.jnt_qposadr[m.joint('vfm_pad_zeta').id]
obj_z = m.jnt_qposadr[m.joint('object_z').id]
body = m.body('object').id
x0 = d.xpos[body].copy()
n = int(0.25 / m.opt.timestep)
rows = np.empty((n, 4))
for i in range(n):
    mujoco.mj_step(m, d)
    f, gap = pad_contact()
    rows[i] = (d.qpos[zeta], d.qpos[obj_z], f, gap)
speed = np.linalg.norm(d.xpos[body] - x0) / 0.25 * 1e3
closed = rows[:, 3] <= 0
gaps = rows[~closed, 3]
print(f"pad normal travel {np.ptp(rows[:, 0]) * 1e6:.2f} um peak to peak, disk {np.ptp(rows[:, 1]) * 1e6:.2f} um")
print(f"force zero on {np.mean(rows[:, 2] <= 1e-9) * 100:.1f} % of steps, apart on {np.mean(~closed) * 100:.1f} %; "
      f"compressed {-np.median(rows[closed, 3]) * 1e6:.3f} um (median, closed), widest gap "
      f"{(gaps.max() if gaps.size else 0.0) * 1e6:.3f} um, median gap {(np.median(gaps) if gaps.size else 0.0) * 1e6:.3f} um")
print(f"force mean {rows[:, 2].mean():.3f} N, peak {rows[:, 2].max():.2f} N; disk speed {speed:.2f} mm/s")
