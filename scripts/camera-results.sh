#!/usr/bin/env bash
# Runs `vfm camera-check` on every object, clean and with webcam realism (seed 1; the disk 200
# frames, the others 100), and writes assets/results/camera-check/{results.json,report.md}; then
# `python3 scripts/results-doc.py` puts the figures into docs/measurements.md.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/vfm/target}"
vfm="$CARGO_TARGET_DIR/release/vfm"
out="$repo/assets/results/camera-check"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
for object in disk utility_knife ruler id_card paper_sheet paperboard cardboard; do
  frames=100
  [ "$object" = disk ] && frames=200
  for realism in clean webcam; do
    "$vfm" camera-check --object "$object" --realism "$realism" --frames "$frames" --seed 1 \
      --json "$work/$object-$realism.json" >/dev/null
  done
done
python3 - "$work" "$out" <<'PY'
import json, pathlib, sys
work, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
keep = ["object", "frames", "seed", "detection_rate", "position_error_mm", "orientation_error_deg",
        "no_visible_marker_draws", "reference_hidden_draws", "mean_visible_object_markers", "mean_markers_used"]
runs = []
for f in sorted(work.glob("*.json")):
    j = json.loads(f.read_text())
    run = {k: j[k] for k in keep}
    run["realism"] = "clean" if j["degradation"]["noise_sigma"] == 0 and j["degradation"]["jpeg_quality"] == 0 else "webcam"
    runs.append(run)
(out / "results.json").write_text(json.dumps({"runs": runs}, indent=2) + "\n")
(out / "report.md").write_text(
    "# `vfm camera-check` on every object\n\n"
    "Made by `scripts/camera-results.sh`: `vfm camera-check --object NAME --realism clean|webcam "
    "--frames N --seed 1` (N = 200 for the disk, 100 for the others). Poses uniform over the "
    "workspace, inclinations 0-30°; occluded draws are kept and counted.\n")
PY
echo "camera-results: wrote $out/results.json"
