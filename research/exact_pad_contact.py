"""The twin's exact pad contact (`--pad-contact exact`, crates/twin/src/pad_contact.rs) written again
on MuJoCo's own Python bindings, from models/scene.xml and its keyframe `vfm_sim` (0.5 N grip): the
pad-object pair keeps MuJoCo's contact for the normal force only (condim 1) and the friction cone
(mu, mu, mu_t) is applied between mj_step1 and mj_step2, one Coulomb impulse per step.

    python3 research/exact_pad_contact.py drift [hz=200] [win=1] [soft]
    python3 research/exact_pad_contact.py circle [cw] [soft] [mut=M] [muts=M]

`drift`: the share of steps with the pad's normal force at zero, its range, and the disk's speed.
`circle`: the COM out to 10 mm from O along a line through O, then once round the circle about O
(a carrot 30 deg ahead); the disk's turn against the area swept. `soft` runs MuJoCo's own cone
instead; `mut`/`muts` set the dynamic/static torsional friction length (m; thesis eq. 4.8 has
both, MuJoCo one). Findings in docs/full-state.md ("The rotation mechanism")."""
import math
import pathlib
import sys

import mujoco
import numpy as np

m = mujoco.MjModel.from_xml_path(str(pathlib.Path(__file__).resolve().parent.parent / 'models' / 'scene.xml'))
mode = sys.argv[1] if len(sys.argv) > 1 else 'drift'
flags = set(a for a in sys.argv[2:] if '=' not in a)
opts = dict(a.split('=') for a in sys.argv[2:] if '=' in a)
pair = m.pair('pad_object').id
MU = m.pair_friction[pair][0]
MUT = float(opts.get('mut', m.pair_friction[pair][2]))
MUTS = float(opts.get('muts', MUT))
SOFT = 'soft' in flags
if SOFT:
    m.pair_friction[pair][2] = MUT
else:
    m.pair_dim[pair] = 1
d = mujoco.MjData(m)
mujoco.mj_resetDataKeyframe(m, d, m.key('vfm_sim').id)
d.ctrl[m.actuator('vfm_erm').id] = 2 * math.pi * float(opts.get('hz', 200))
pad, obj = m.geom('vfm_pad_contact').id, m.geom('object_collision').id
tip, body = m.body('vfm_sleeve_tip').id, m.body('object').id
base = m.body_parentid[m.body('vfm_shaft').id]
wrench = np.zeros(6)
jp_o, jr_o, jp_t, jr_b = (np.zeros((3, m.nv)) for _ in range(4))
state = {'normal': 0.0, 'free_accel': np.zeros(m.nv)}


def pad_contact():
    for i in range(d.ncon):
        c = d.contact[i]
        if {c.geom1, c.geom2} == {pad, obj}:
            return i, c
    return None, None


def step():
    """One step; returns the pad's normal force (N)."""
    if SOFT:
        mujoco.mj_step(m, d)
        i, c = pad_contact()
        if c is None:
            return 0.0
        mujoco.mj_contactForce(m, d, i, wrench)
        return wrench[0]
    mujoco.mj_step1(m, d)
    i, c = pad_contact()
    force = np.zeros(m.nv)
    if c is not None and state['normal'] > 0:
        mujoco.mj_jac(m, d, jp_o, jr_o, c.pos, body)
        mujoco.mj_jac(m, d, jp_t, None, c.pos, tip)
        mujoco.mj_jacBody(m, d, None, jr_b, base)
        J = np.vstack([c.frame[3:6] @ (jp_o - jp_t), c.frame[6:9] @ (jp_o - jp_t), c.frame[0:3] @ (jr_o - jr_b)])
        if MUT <= 0:
            J = J[:2]  # no torsional friction: no spin row
        inv_mass_jt = np.zeros((len(J), m.nv))
        mujoco.mj_solveM(m, d, inv_mass_jt, J)
        A = J @ inv_mass_jt.T
        predicted = J @ (d.qvel + m.opt.timestep * state['free_accel'])
        stopping = -np.linalg.solve(A, predicted) / m.opt.timestep
        n = state['normal']
        static = np.array([MU, MU, MUTS])[:len(J)] * n
        cone = np.array([MU, MU, MUT])[:len(J)] * n
        if np.sum((stopping / static) ** 2) <= 1.0:
            impulse = stopping
        else:
            scaled = cone * predicted
            impulse = -cone * scaled / np.linalg.norm(scaled)
        force = J.T @ impulse
    d.qfrc_applied[:] = force
    mujoco.mj_step2(m, d)
    state['normal'] = 0.0
    if c is not None:
        mujoco.mj_contactForce(m, d, i, wrench)
        state['normal'] = max(wrench[0], 0.0)
    friction_accel = np.zeros((1, m.nv))
    mujoco.mj_solveM(m, d, friction_accel, force.reshape(1, -1))
    state['free_accel'] = d.qacc - friction_accel[0]
    return state['normal']


label = 'MuJoCo cone' if SOFT else 'exact'
if mode == 'drift':
    dt = m.opt.timestep
    for _ in range(int(0.3 / dt)):
        step()
    x0 = d.xpos[body].copy()
    window = float(opts.get('win', 1.0))
    normal = np.array([step() for _ in range(int(window / dt))])
    speed = np.linalg.norm(d.xpos[body] - x0) / window * 1e3
    print(f"{label}: pad force zero on {np.mean(normal <= 0) * 100:.1f} % of steps, {normal.min():.3f}-{normal.max():.3f} N, "
          f"speed {speed:.2f} mm/s")
else:
    sense = -1.0 if 'cw' in flags else 1.0
    qx, qy, qyaw = (m.joint(n).qposadr[0] for n in ('object_x', 'object_y', 'object_yaw'))
    steer = m.actuator('vfm_steer_motor').id
    com = lambda: np.array([d.qpos[qx], d.qpos[qy]])
    def drive(theta, steps=50):
        d.ctrl[steer] = 2.0 * theta  # the bevel gear, 2:1
        for _ in range(steps):
            step()
    r = 0.010
    while np.linalg.norm([r, 0.0] - com()) > 0.5e-3:
        g = np.array([r, 0.0]) - com()
        drive(math.atan2(g[1], g[0]))
    yaw0, area, swept_angle, prev = d.qpos[qyaw], 0.0, 0.0, com()
    while abs(swept_angle) < 2 * math.pi:
        c = com()
        carrot = math.atan2(c[1], c[0]) + sense * math.radians(30)
        g = r * np.array([math.cos(carrot), math.sin(carrot)]) - c
        drive(math.atan2(g[1], g[0]))
        c = com()
        cross = prev[0] * c[1] - prev[1] * c[0]
        area += 0.5 * cross
        swept_angle += math.atan2(cross, prev @ c)
        prev = c
    turn = math.degrees(d.qpos[qyaw] - yaw0)
    print(f"{label}, torsion {MUTS * 1e3:g} mm static / {MUT * 1e3:g} mm sliding: swept {area * 1e6:+.0f} mm2, "
          f"turned {turn:+.2f} deg, {turn / (area * 1e6):+.4f} deg/mm2")
