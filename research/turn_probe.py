"""The rotation mechanism, checked with MuJoCo's own Python bindings on models/scene.xml: the COM
is driven out to 10 mm from O along a line through O, then once round the circle of 10 mm about O
(the steering aimed at a carrot 30 deg ahead on it) and the disk's turn is compared with the area the COM swept about O
and with angular momentum about O: with every in-plane force at O, I_c dphi = -m (c - O) x dc, so
dphi = -2 (m / I_c) A. `python3 research/turn_probe.py [CONDIM [SENSE [TORSIONAL_M]]]` (4: the shipped pad, 3: no
torsional friction; SENSE 1 counter-clockwise, -1 clockwise). Findings in docs/full-state.md ("The rotation mechanism")."""
import pathlib, sys, math, mujoco, numpy as np
m = mujoco.MjModel.from_xml_path(str(pathlib.Path(__file__).resolve().parent.parent / 'models' / 'scene.xml'))
pair = m.pair('pad_object').id
if len(sys.argv) > 1: m.pair_dim[pair] = int(sys.argv[1])
sense = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
if len(sys.argv) > 3: m.pair_friction[pair][2] = float(sys.argv[3])
d = mujoco.MjData(m)
mujoco.mj_resetDataKeyframe(m, d, m.key('vfm_sim').id)
qx, qy, qyaw = (m.joint(n).qposadr[0] for n in ('object_x', 'object_y', 'object_yaw'))
steer = m.actuator('vfm_steer_motor').id
bid = m.body('object').id
mass, inertia = m.body_mass[bid], m.body_inertia[bid][2]
def com(): return np.array([d.qpos[qx], d.qpos[qy]])
# which way does theta drive? a short probe at theta = 0 from the keyframe
start = mujoco.MjData(m); mujoco.mj_resetDataKeyframe(m, start, m.key('vfm_sim').id)
def drive(theta): d.ctrl[steer] = 2.0 * theta  # bevel gear 2:1
c0 = com().copy(); drive(0.0)
for _ in range(5000): mujoco.mj_step(m, d)
dc = com() - c0; offset = -math.atan2(dc[1], dc[0])  # theta + offset points the drift
mujoco.mj_resetDataKeyframe(m, d, m.key('vfm_sim').id)
r = 0.010; dt = m.opt.timestep
# out to the circle along a line through O (no sweep), then round it
c = com(); a_goal = 0.0
goal = np.array([r, 0.0])
while np.linalg.norm(goal - com()) > 0.5e-3:
    g = goal - com(); drive(math.atan2(g[1], g[0]) + offset)
    for _ in range(50): mujoco.mj_step(m, d)
yaw0 = d.qpos[qyaw]; area = 0.0; prev = com().copy(); travelled = 0.0
while True:
    c = com(); ang = math.atan2(c[1], c[0])
    carrot = ang + sense * math.radians(30)
    g = r * np.array([math.cos(carrot), math.sin(carrot)]) - c
    drive(math.atan2(g[1], g[0]) + offset)
    for _ in range(50): mujoco.mj_step(m, d)
    c = com(); area += 0.5 * (prev[0] * c[1] - prev[1] * c[0]); travelled += math.atan2(prev[0] * c[1] - prev[1] * c[0], prev @ c); prev = c.copy()
    if abs(travelled) >= 2 * math.pi: break
turn = math.degrees(d.qpos[qyaw] - yaw0)
free = -math.degrees(2 * mass / inertia * area)
print(f"condim {m.pair_dim[pair]} torsional {m.pair_friction[pair][2]*1e3:g} mm: swept {area*1e6:+.0f} mm2, turned {turn:+.2f} deg; a body with no torque about O: {free:+.2f} deg "
      f"({turn/free*100:.0f} %); {turn/(area*1e6):+.4f} deg/mm2")
