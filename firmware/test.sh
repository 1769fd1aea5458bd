#!/usr/bin/env bash
# firmware/test.sh: install what the firmware checks need, cross-build both boards, print their
# sizes, run the host tests, then the QEMU firmware-in-the-loop test. Idempotent; CI calls it.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cache="${VFM_CACHE_DIR:-$HOME/.cache/vfm}"
target=thumbv7em-none-eabihf
boards=(nucleo-f446re qemu-netduinoplus2)

step() { printf '\n==> %s\n' "$*"; }

as_root() {
    if [ "$(id -u)" = 0 ]; then
        "$@"
    else
        echo "error: '$*' needs root; run: sudo $*" >&2
        exit 1
    fi
}

step "toolchain: $target"
if ! command -v rustup >/dev/null; then
    echo "error: rustup not found; the board builds need 'rustup target add $target'" >&2
    exit 1
fi
if ! rustup target list --installed | grep -qx "$target"; then
    rustup target add "$target"
fi

step "qemu-system-arm"
if ! command -v qemu-system-arm >/dev/null; then
    export DEBIAN_FRONTEND=noninteractive
    # A fresh machine may have stale package lists: update only when the first try fails.
    as_root apt-get install -y --no-install-recommends qemu-system-arm \
        || { as_root apt-get update && as_root apt-get install -y --no-install-recommends qemu-system-arm; }
fi
qemu-system-arm --version | head -n 1

elf_of() { echo "$cache/fw-$1-target/$target/release/vfm-$1"; }

for board in "${boards[@]}"; do
    step "cross-build $board (release)"
    # Built from inside the board folder so its .cargo/config.toml (target, linker script) applies.
    (cd "$here/$board" && CARGO_TARGET_DIR="$cache/fw-$board-target" cargo build --release --locked)
done

# Sizes from the ELF's allocated sections: text = code + read-only data (+ vectors), data =
# initialised RAM (also stored in flash), bss = zeroed RAM.
print_size() {
    local elf="$1"
    if command -v llvm-size >/dev/null; then
        llvm-size "$elf"
    elif command -v arm-none-eabi-size >/dev/null; then
        arm-none-eabi-size "$elf"
    else
        python3 - "$elf" <<'PY'
import struct, sys
path = sys.argv[1]
data = open(path, "rb").read()
assert data[:4] == b"\x7fELF" and data[4] == 1, "expects a 32-bit ELF"
shoff, = struct.unpack_from("<I", data, 0x20)
shentsize, shnum = struct.unpack_from("<HH", data, 0x2E)
text = dat = bss = 0
for i in range(shnum):
    _, sh_type, flags, _, _, size = struct.unpack_from("<IIIIII", data, shoff + i * shentsize)
    if not flags & 0x2:          # SHF_ALLOC
        continue
    if sh_type == 8:             # SHT_NOBITS
        bss += size
    elif flags & 0x1:            # SHF_WRITE
        dat += size
    else:
        text += size
print(f"   text\t   data\t    bss\tfilename\n{text:7}\t{dat:7}\t{bss:7}\t{path}")
PY
    fi
}

step "binary sizes"
for board in "${boards[@]}"; do
    print_size "$(elf_of "$board")"
done

export CARGO_TARGET_DIR="$cache/firmware-target"
step "host tests: vfm-proto, vfm-logic, vfm-link"
(cd "$here" && cargo test --workspace --locked -- --skip qemu_firmware)

step "firmware in the loop: QEMU netduinoplus2 driven by vfm-link over a pty"
(cd "$here" && VFM_QEMU_ELF="$(elf_of qemu-netduinoplus2)" \
    cargo test --locked -p vfm-link --test qemu_fil -- --nocapture)
