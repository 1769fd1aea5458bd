#!/usr/bin/env bash
# Set-up (idempotent), then every test: the twin and host crates, then the firmware (host tests,
# cross-builds, firmware-in-the-loop under QEMU).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
bash scripts/setup.sh
# The build cache lives outside the clone so fresh clones (CI) rebuild incrementally.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/vfm/target}"
cargo test --release "$@"
if [ -f firmware/test.sh ]; then
  bash firmware/test.sh
fi
