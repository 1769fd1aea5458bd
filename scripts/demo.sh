#!/usr/bin/env bash
# Set-up (idempotent), then the main job: the twin drives the grasped PLA disk by vibration on the
# embedded default scene (Gen3 + 2F-85 + VFM), and writes out/sim.json. Extra arguments go to `vfm sim`.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
bash scripts/setup.sh
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/vfm/target}"
cargo build --release --quiet
"$CARGO_TARGET_DIR/release/vfm" sim --freq-hz 200 --spin ccw --steer-deg 30 --grip-n 0.5 --object disk \
  --duration-s 2 --json out/sim.json "$@"
