#!/usr/bin/env bash
# The crate graph's rules, checked on the resolved dependency trees (not on `use` lines):
# - vfm-core knows no backend: no mujoco-rs, opencv, rerun or serialport anywhere below it;
# - vfm-vision knows no simulator or viewer; vfm-twin and vfm-hw no viewer; vfm-log no backend;
# - nothing but the research crate depends on vfm-research.
set -euo pipefail
cd "$(dirname "$0")/.."
failed=0
forbid() { # crate, then the packages that must not appear in its normal dependency tree
  local crate=$1; shift
  local tree
  tree=$(cargo tree -p "$crate" -e normal --prefix none --format '{p}' 2>/dev/null | awk '{print $1}' | sort -u)
  for banned in "$@"; do
    if grep -qx "$banned" <<<"$tree"; then
      echo "check-deps: $crate depends on $banned, which its layer must not know" >&2
      cargo tree -p "$crate" -e normal -i "$banned" >&2 || true
      failed=1
    fi
  done
}
forbid vfm-core mujoco-rs opencv rerun serialport vfm-link vfm-vision vfm-twin vfm-hw vfm-log vfm-experiments
forbid vfm-vision mujoco-rs rerun vfm-twin vfm-hw vfm-log vfm-experiments
forbid vfm-twin rerun vfm-hw vfm-log vfm-experiments
forbid vfm-hw mujoco-rs rerun opencv vfm-twin vfm-vision vfm-log vfm-experiments
forbid vfm-log mujoco-rs opencv serialport vfm-twin vfm-vision vfm-hw vfm-experiments
forbid vfm-experiments vfm-hw
forbid vfm vfm-research
if [ "$failed" -ne 0 ]; then exit 1; fi
echo "check-deps: the crate graph keeps its directions"
