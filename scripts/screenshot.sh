#!/usr/bin/env bash
# Records `vfm demo` (the disk driven to a goal and around a circle, camera in the loop), serves it
# with Rerun's web viewer bound to 127.0.0.1 and screenshots the viewer with headless Chromium (WebGL
# on SwiftShader): assets/screenshots/rerun_demo.png by default.
# Needs: the `rerun` CLI (`scripts/setup.sh --viewer` installs rerun-sdk==0.36.3) and Chromium
# (`apt-get install chromium`).
# usage: scripts/screenshot.sh [OUT.png] [extra vfm demo flags...]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$repo/assets/screenshots/rerun_demo.png}
shift || true
width=${VFM_SCREENSHOT_WIDTH:-1600} height=${VFM_SCREENSHOT_HEIGHT:-1000}
web_port=${VFM_SCREENSHOT_WEB_PORT:-9090} grpc_port=${VFM_SCREENSHOT_GRPC_PORT:-9876} devtools_port=${VFM_SCREENSHOT_DEVTOOLS_PORT:-9222}
wait_s=${VFM_SCREENSHOT_WAIT_S:-60}

cache="${XDG_CACHE_HOME:-$HOME/.cache}/vfm"
[ -x "$cache/viewer/bin/rerun" ] && PATH="$cache/viewer/bin:$PATH"
command -v rerun >/dev/null || { echo "screenshot: no rerun CLI; scripts/setup.sh --viewer installs it" >&2; exit 1; }
chromium=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
[ -n "$chromium" ] || { echo "screenshot: no Chromium; apt-get install chromium" >&2; exit 1; }
version=$(rerun --version 2>/dev/null | awk 'NR == 1 {print $2}') || true
[ "$version" = "0.36.3" ] || echo "screenshot: warning: rerun CLI is $version, the SDK is 0.36.3" >&2
rerun analytics disable >/dev/null 2>&1 || true

work=$(mktemp -d)
pids=()
cleanup() {
  # Each helper runs in its own process group (setsid): end the group, the viewer's and Chromium's children too.
  for pid in "${pids[@]}"; do kill -- "-$pid" 2>/dev/null || kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$work" 2>/dev/null || true
}
trap cleanup EXIT

bash "$repo/scripts/setup.sh"
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$HOME/.cache/vfm/target}
(cd "$repo" && cargo build --release --quiet)
rrd="$work/demo.rrd"
"$CARGO_TARGET_DIR/release/vfm" demo --json "$work/demo.json" "$@" --save "$rrd"

setsid rerun --serve-web "$rrd" --bind 127.0.0.1 --web-viewer-port "$web_port" --port "$grpc_port" >"$work/rerun.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do
  grep -q "Hosting a web-viewer" "$work/rerun.log" && break
  sleep 0.2
done
url="http://127.0.0.1:$web_port/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A$grpc_port%2Fproxy"
setsid "$chromium" --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --disable-background-networking \
  --disable-component-update --disable-sync --no-first-run --user-data-dir="$work/chromium" \
  --remote-debugging-address=127.0.0.1 --remote-debugging-port="$devtools_port" --window-size="$width,$height" \
  "$url" >"$work/chromium.log" 2>&1 &
pids+=($!)
echo "screenshot: waiting ${wait_s} s for the web viewer to load the recording"
sleep "$wait_s"
mkdir -p "$(dirname "$out")"
python3 "$repo/scripts/cdp_screenshot.py" "$devtools_port" "$out"
