#!/usr/bin/env bash
# Idempotent set-up for a fresh Debian/Ubuntu machine: system packages, the MuJoCo 3.17.0 library
# (from the `mujoco==3.17.0` PyPI wheel) and the firmware's rustup target. Safe to run every time.
# `--viewer` also installs the pinned Rerun viewer (rerun-sdk==0.36.3, the SDK's version) into a venv
# in the cache; its `rerun` is then ~/.cache/vfm/viewer/bin/rerun.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cache="${XDG_CACHE_HOME:-$HOME/.cache}/vfm"
mkdir -p "$cache"
viewer=0
for arg in "$@"; do
  case "$arg" in
    --viewer) viewer=1 ;;
    *) echo "setup: unknown option $arg (the one option is --viewer)" >&2; exit 2 ;;
  esac
done

apt_packages=(libegl1 libegl-mesa0 libgl1-mesa-dri libopencv-dev clang libclang-dev qemu-system-arm python3-pip fonts-dejavu-core xvfb xauth libgl1 libglx-mesa0 libx11-xcb1 libxcursor1 libxrandr2 libxi6 libxkbcommon-x11-0)
[ "$viewer" -eq 1 ] && apt_packages+=(python3-venv)
missing=()
for p in "${apt_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing Debian packages: ${missing[*]}" >&2
    echo "setup: run this once, then re-run the command:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# MuJoCo: mujoco-rs 7.0.0 panics on any other version, so the wheel is pinned exactly.
mujoco_version=3.17.0
lib_dir="$repo/.mujoco/lib"
if [ ! -f "$lib_dir/libmujoco.so.$mujoco_version" ]; then
  wheel_dir="$cache/wheels"
  mkdir -p "$wheel_dir"
  if ! ls "$wheel_dir"/mujoco-$mujoco_version-*.whl >/dev/null 2>&1; then
    echo "setup: downloading the mujoco==$mujoco_version wheel (for libmujoco.so only)"
    python3 -m pip download --quiet --no-deps --only-binary=:all: --platform manylinux_2_28_x86_64 \
      --python-version 3.11 "mujoco==$mujoco_version" -d "$wheel_dir"
  fi
  wheel=$(ls "$wheel_dir"/mujoco-$mujoco_version-*.whl | head -n 1)
  mkdir -p "$lib_dir"
  python3 - "$wheel" "$lib_dir" "$mujoco_version" <<'PY'
import sys, zipfile, os
wheel, lib_dir, version = sys.argv[1:]
name = f"mujoco/libmujoco.so.{version}"
with zipfile.ZipFile(wheel) as z:
    data = z.read(name)
    licence = next((n for n in z.namelist() if n.endswith("LICENSE") or "LICENSE" in n.rsplit("/", 1)[-1]), None)
    if licence:
        open(os.path.join(lib_dir, "MUJOCO_LICENSE"), "wb").write(z.read(licence))
tmp = os.path.join(lib_dir, f".libmujoco.so.{version}.tmp")
open(tmp, "wb").write(data)
os.replace(tmp, os.path.join(lib_dir, f"libmujoco.so.{version}"))
PY
  ln -sf "libmujoco.so.$mujoco_version" "$lib_dir/libmujoco.so"
  echo "setup: MuJoCo $mujoco_version in $lib_dir"
fi

# The firmware cross-builds for the Nucleo's Cortex-M4F.
if command -v rustup >/dev/null 2>&1; then
  rustup target list --installed | grep -q thumbv7em-none-eabihf || rustup target add thumbv7em-none-eabihf
fi

# The viewer, pinned to the SDK's version (a newer viewer may not read this SDK's recordings).
if [ "$viewer" -eq 1 ]; then
  rerun_version=0.36.3
  venv="$cache/viewer"
  if [ ! -x "$venv/bin/rerun" ] || [ "$("$venv/bin/rerun" --version 2>/dev/null | awk 'NR == 1 {print $2}')" != "$rerun_version" ]; then
    echo "setup: installing the Rerun viewer $rerun_version into $venv (about 100 MB)"
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet "rerun-sdk==$rerun_version"
  fi
  "$venv/bin/rerun" analytics disable >/dev/null 2>&1 || true
  echo "setup: the Rerun viewer is $venv/bin/rerun"
fi
