#!/usr/bin/env python3
"""Writes docs/measurements.md from assets/results/*/results.json: the measured figures of every
shipped run, each with the date and commit that produced it (the commit that last wrote its results).
Never edit docs/measurements.md by hand: re-run the experiment, commit its results, then run this."""
import json
import pathlib
import subprocess
import sys

repo = pathlib.Path(__file__).resolve().parent.parent
results = repo / "assets" / "results"


def provenance(path):
    out = subprocess.run(["git", "log", "-1", "--format=%h %cs", "--", str(path)], cwd=repo, capture_output=True, text=True)
    fields = out.stdout.split()
    return (fields[0], fields[1]) if len(fields) == 2 else ("uncommitted", "not yet committed")


def ms(v, digits=2):
    """mean ± std from {"mean", "std"}."""
    if v is None or v.get("mean") is None:
        return "—"
    if v.get("std") is None:
        return f"{v['mean']:.{digits}f}"
    return f"{v['mean']:.{digits}f} ± {v['std']:.{digits}f}"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def goals(j):
    rows = [
        [mode, f"{j[mode]['reached']}/{j[mode]['trials']}", ms(j[mode]["error_mm"]), ms(j[mode]["orientation_change_deg"]),
         ms(j[mode]["path_length_mm"])]
        for mode in ("direct", "via_origin")
    ]
    note = f"rig {j.get('rig')}, poses {j.get('pose')}, seed {j.get('seed')}, goals within {j.get('goal_radius_mm')} mm of O"
    if j.get("arm"):
        note += f", arm {j['arm']}"
    if j.get("pad_contact"):
        note += f", pad contact {j['pad_contact']}"
    if j.get("wall_time_s"):
        note += f"; {j['trials']} trials per chain in {j['wall_time_s']:.0f} s wall on {j.get('cores')} cores"
    return note, table(["mode", "reached", "final error (mm)", "orientation change (deg)", "path length (mm)"], rows)


def paths(j):
    rows = [[name, f"{j[name]['completed']}/{j[name]['runs']}", ms(j[name]["rmse_mm"]), ms(j[name]["orientation_change_deg"])]
            for name in ("rectangle", "circle")]
    return f"rig {j.get('rig')}, poses {j.get('pose')}", table(["path", "completed", "RMSE (mm)", "orientation change (deg)"], rows)


def objects(j):
    rows = []
    for o in j["objects"]:
        rows.append([o["name"], ms(o.get("velocity_mm_s")), ms(o.get("thesis_velocity_mm_s")), o.get("motion", "—"),
                     ms(o.get("accuracy_mm")), f"{o.get('reached', 0)}/{o.get('goals', 0)}"])
    return setup_note(j), table(["object", "speed (mm/s)", "thesis (mm/s)", "motion", "accuracy (mm)", "goals reached"], rows)


def frequency(j):
    rows = [[f"{p['freq_hz']:.0f}", ms(p["velocity_mm_s"])] for p in j["points"]]
    return setup_note(j) + f", object {j.get('object')}, grip {j.get('grip_n')} N", table(["frequency (Hz)", "speed (mm/s)"], rows)


def inclination(j):
    rows = [[f"{p['inclination_deg']:.0f}", f"{p['grip_n']:.3f}", ms(p.get("velocity_mm_s")),
             "—" if p.get("uphill_mm_s") is None else f"{p['uphill_mm_s']:.2f}", "yes" if p.get("slid_out") else "no"]
            for p in j["points"]]
    note = setup_note(j) + f", grips {j.get('low_grip_n')} / {j.get('high_grip_n')} N, switch at {j.get('switch_deg')} deg"
    return note, table(["inclination (deg)", "grip (N)", "speed (mm/s)", "uphill (mm/s)", "slid out"], rows)


def setup_note(j):
    s = j.get("setup", {})
    return ", ".join(f"{k} {s[k]}" for k in ("rig", "model", "scene", "poses") if s.get(k) is not None)


def calibration(directory):
    params = json.loads((directory / "params.json").read_text())
    rows = []
    for section, values in params.items():
        if isinstance(values, dict):
            for name, v in values.items():
                if isinstance(v, dict) and "value" in v:
                    rows.append([f"{section}.{name}", v["value"], v.get("source", "")])
    return "the fitted parameter file (`--params assets/results/calibration/params.json`)", table(["parameter", "value", "source"], rows)


def camera(j):
    rows = []
    for r in j["runs"]:
        p, o = r["position_error_mm"], r["orientation_error_deg"]
        rows.append([r["object"].replace("_", " "), r["realism"], r["frames"], f"{r['detection_rate'] * 100:.0f} %",
                     f"{p['mean']:.2f} / {p['p95']:.2f} / {p['max']:.2f}", f"{o['mean']:.2f} / {o['p95']:.2f} / {o['max']:.2f}",
                     r["no_visible_marker_draws"], f"{r['mean_markers_used']:.1f}"])
    return ("seed 1, poses uniform over the workspace, inclinations 0-30°",
            table(["object", "realism", "frames", "detection", "position error mean / p95 / max (mm)",
                   "yaw error mean / p95 / max (deg)", "no board marker in view", "markers used"], rows))


def full_state(j):
    truth = lambda k: ms(j.get(k)) if j.get(k) else "—"
    rows = [["position error (mm)", ms(j["position_error_mm"]), truth("true_position_error_mm")],
            ["orientation error (deg)", ms(j["orientation_error_deg"]), truth("true_orientation_error_deg")],
            ["time (s)", ms(j["time_s"]), ""],
            ["path length (mm)", ms(j["path_length_mm"]), ""],
            ["success", f"{j['successes']}/{j['trials']} ({j['success_rate'] * 100:.0f} %)", ""]]
    note = (f"rig {j.get('rig')}, poses {j.get('pose')}, seed {j.get('seed')}, goals within {j.get('goal_radius_mm')} mm "
            f"of O and ±{j.get('max_phi_deg')}°, success within {j.get('success_position_mm')} mm and "
            f"{j.get('success_orientation_deg')}° (by ground truth where known)")
    if j.get("pad_contact"):
        note += f", pad contact {j['pad_contact']}"
    return note, table(["", "measured", "ground truth"], rows)


def camera_bound(r):
    rows = []
    for run in r["runs"]:
        p = run["position_error_mm"]
        refused = ", ".join(f"{k} {v}" for k, v in sorted(run["not_tracked"].items())) or "—"
        rows.append([run["object"], run["realism"], str(run["frames"]), f"{run['detection_rate'] * 100:.1f} %",
                     f"{p['mean']:.3f} / {p['p95']:.3f} / {p['max']:.2f}", str(run["kept_over_2_mm"]), refused])
    seeds = r["runs"][0]["seeds"]
    return (f"seeds {seeds[0]}-{seeds[1]}, 50 frames each; the error of the poses kept",
            table(["object", "realism", "frames", "detection", "position error mean / p95 / max (mm)",
                   "kept poses over 2 mm", "refused (reason: frames)"], rows))


def bench(j):
    m = j["machine"]
    rows = [[s["scene"], f"{s['real_time_factor']:.2f}x", f"{s['vs_finger_scene']:.2f}x", f"{s['loop_overhead'] * 100:+.1f} %"]
            for s in j["scenes"]]
    body = table(["scene", "real time", "cost over the finger scene", "loop overhead"], rows)
    c = j.get("camera")
    if c:
        cpu = "total_cpu_ms" in c
        body += "\n\n" + table(["camera frame (ms)", "render + read-back", "realism", "detection", "fit"]
                               + (["CPU time, all threads (render)"] if cpu else []) + ["position error (mm)"],
                               [[f"{c['total_ms']:.1f}", f"{c['render_ms']:.1f}", f"{c['degrade_ms']:.1f}", f"{c['detect_ms']:.1f}",
                                 f"{c['fit_ms']:.1f}"] + ([f"{c['total_cpu_ms']:.1f} ({c['render_cpu_ms']:.1f})"] if cpu else [])
                                + [f"{c['position_error_mean_mm']:.2f}"]])
    loop = j.get("closed_loop")
    if loop:
        body += "\n\n" + table(["closed loop (wall s per simulated s)", "truth", "camera, one thread", "camera, two threads"],
                               [["goal (14, -12) mm, full scene, arm fixed", f"{loop['truth_s_per_s']:.2f}",
                                 f"{loop['camera_one_thread_s_per_s']:.2f} (+{loop['camera_cost_one_thread'] * 100:.0f} %)",
                                 f"{loop['camera_two_threads_s_per_s']:.2f} (+{loop['camera_cost_two_threads'] * 100:.0f} %)"]]
                               + ([["the same, CPU s (all threads) per simulated s", f"{loop['truth_cpu_s_per_s']:.2f}",
                                    f"{loop['camera_one_thread_cpu_s_per_s']:.2f}", f"{loop['camera_two_threads_cpu_s_per_s']:.2f}"]]
                                  if "truth_cpu_s_per_s" in loop else []))
    return f"`vfm bench --camera` on {m['cores']} cores ({m['cpu']}), built from `{m['commit']}`", body


KINDS = {"bench": bench, "full-state": full_state, "camera-bound": camera_bound, "camera": camera, "goals": goals, "paths": paths, "objects": objects, "frequency": frequency, "inclination": inclination}


def main():
    out = ["# Measured figures", "",
           "Generated by `scripts/results-doc.py` from `assets/results/*/results.json`; each section names the commit and",
           "date of the run that wrote it. Re-run an experiment (its command is in its `report.md`), commit the results,",
           "then regenerate this file. The thesis' own figures are in the `thesis` columns where a protocol has them.", ""]
    for directory in sorted(p for p in results.iterdir() if p.is_dir()):
        name = directory.name
        source = directory / "results.json"
        if name == "calibration":
            commit, date = provenance(directory / "params.json")
            note, body = calibration(directory)
        else:
            if not source.exists():
                continue
            kind = {"camera-check": "camera", "camera-bound": "camera-bound", "bench": "bench"}.get(name) or next(
                (k for k in KINDS if name.startswith(f"experiment-{k}")), None)
            if kind is None:
                continue
            commit, date = provenance(source)
            note, body = KINDS[kind](json.loads(source.read_text()))
        report = "report.md" if (directory / "report.md").exists() else "results.json"
        out += [f"## {name}", "", f"Run of {date}, commit `{commit}`; {note}. Full report: "
                f"[`assets/results/{name}/{report}`](../assets/results/{name}/{report}).", "", body, ""]
    target = repo / "docs" / "measurements.md"
    target.write_text("\n".join(out))
    print(f"results-doc: wrote {target.relative_to(repo)}", file=sys.stderr)


if __name__ == "__main__":
    main()
