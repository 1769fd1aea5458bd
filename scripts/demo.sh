#!/usr/bin/env bash
# Set-up (idempotent), then the main job: the twin (MuJoCo, the embedded default scene, its camera in
# the loop through the ArUco tracker) drives the disk to a goal and around a circle. Writes
# out/demo.rrd (the Rerun recording) and out/demo.json, and opens the recording in the Rerun viewer
# when one is installed (`scripts/setup.sh --viewer`). Extra arguments go to `vfm demo`.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
bash scripts/setup.sh
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/vfm/target}"
vfm="$CARGO_TARGET_DIR/release/vfm"
if [ ! -x "$vfm" ]; then
  echo "demo: first build of vfm and its dependencies (MuJoCo, OpenCV and Rerun bindings): about 20 minutes on 2 cores; later builds take seconds"
fi
start=$(date +%s)
cargo build --release
echo "demo: built in $(( $(date +%s) - start )) s"
"$vfm" demo "$@"
viewer=$(command -v rerun || true)
[ -n "$viewer" ] || viewer="${XDG_CACHE_HOME:-$HOME/.cache}/vfm/viewer/bin/rerun"
if [ -x "$viewer" ] && [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  "$viewer" out/demo.rrd >/dev/null 2>&1 &
  echo "demo: opened out/demo.rrd in the Rerun viewer"
elif [ -x "$viewer" ]; then
  echo "demo: no display here; open the recording on a machine with one: $viewer out/demo.rrd"
else
  echo "demo: open the recording with the Rerun viewer: rerun out/demo.rrd"
  echo "      (scripts/setup.sh --viewer installs the pinned viewer, rerun-sdk==0.36.3)"
fi
