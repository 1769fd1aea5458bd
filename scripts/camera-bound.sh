#!/usr/bin/env bash
# The camera check's error bound over many draws: `vfm camera-check` on every object, clean and with
# webcam realism, seeds 1-20, 50 frames each (14,000 frames; two at a time), and writes
# assets/results/camera-bound/{results.json,report.md}: per object and realism the detection rate,
# the error of the poses kept, how many are over 2 mm, and why frames were refused.
# `SURVEY_DIR=DIR` keeps the per-run JSON there (and reuses what it finds).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/vfm/target}"
export VFM="$CARGO_TARGET_DIR/release/vfm"
out="$repo/assets/results/camera-bound"
work="${SURVEY_DIR:-$(mktemp -d)}"
mkdir -p "$out" "$work"
export WORK="$work"
for object in disk id_card utility_knife ruler paper_sheet paperboard cardboard; do
  for realism in clean webcam; do
    for seed in $(seq 1 20); do echo "$object $realism $seed"; done
  done
done | xargs -P 2 -n 3 sh -c '[ -s "$WORK/$1-$2-$3.json" ] || "$VFM" camera-check --frames 50 \
  --seed "$3" --realism "$2" --object "$1" --json "$WORK/$1-$2-$3.json" >/dev/null' sh
python3 - "$work" "$out" <<'PY'
import json, pathlib, sys
work, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
agg = {}
for f in sorted(work.glob("*.json")):
    obj, realism, seed = f.stem.rsplit("-", 2)
    a = agg.setdefault((obj, realism), {"frames": 0, "kept": [], "not_tracked": {}, "seeds": set()})
    a["seeds"].add(int(seed))
    for p in json.loads(f.read_text())["per_frame"]:
        a["frames"] += 1
        if p["position_error_mm"] is not None:
            a["kept"].append(p["position_error_mm"])
        else:
            r = p["not_tracked"]["reason"]
            a["not_tracked"][r] = a["not_tracked"].get(r, 0) + 1
runs = []
for (obj, realism), a in sorted(agg.items()):
    k = sorted(a["kept"])
    runs.append({"object": obj, "realism": realism, "seeds": [min(a["seeds"]), max(a["seeds"])],
                 "frames": a["frames"], "detection_rate": len(k) / a["frames"],
                 "position_error_mm": {"mean": sum(k) / len(k), "p95": k[int(0.95 * (len(k) - 1))], "max": k[-1]},
                 "kept_over_2_mm": sum(e > 2.0 for e in k), "not_tracked": a["not_tracked"]})
(out / "results.json").write_text(json.dumps({"runs": runs}, indent=2) + "\n")
(out / "report.md").write_text(
    "# The camera check's error bound\n\n"
    "Made by `scripts/camera-bound.sh`: `vfm camera-check --object NAME --realism clean|webcam "
    "--frames 50 --seed S` for S = 1..20 (1,000 frames per object and realism). The figures are of the "
    "poses the tracker kept; `not_tracked` counts the frames it refused, by reason (`uncertain`: the "
    "pose's predicted error was over 0.6 mm).\n")
PY
echo "camera-bound: wrote $out/results.json"
