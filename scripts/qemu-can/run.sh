#!/bin/bash
# The kernel-CAN test: the puck emulator and the hw backend over a real kernel CAN stack (vcan0).
#
#   scripts/qemu-can/run.sh --test-emu BUILD/tests/test_emu --fingerbench BUILD/bench/fingerbench \
#                           [--cache BUILD/qemu-cache] [--timeout 600]
#
# Where this kernel can create vcan0 (`ip link add dev vcan0 type vcan`), guest-test.sh runs here
# directly. Otherwise (no CAN in the kernel, e.g. EAFNOSUPPORT in CI) Debian's own kernel boots
# under qemu-system-x86_64 -accel tcg with an initramfs holding static busybox, the can, can-raw,
# can-dev and vcan modules, both binaries with their shared libraries, and the scenario/object
# data; guest-test.sh runs inside and reports `GUEST-EXIT-CODE: rc` on the serial console.
# Kernel and modules are extracted once from `apt-get download linux-image-<ver>-amd64` into the
# cache folder (about 10 MB kept, never committed). See shared/reference/kernel-can-under-qemu.md.
#
# Exit codes: 0 pass, 1 fail (test failed, guest panicked, qemu timed out), 77 skip (neither a vcan
# here nor qemu + a kernel obtainable; the reason is printed loudly).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
test_emu="" fingerbench="" cache="" timeout_s=600
while [ $# -gt 0 ]; do
  case "$1" in
    --test-emu) test_emu=$2; shift 2 ;;
    --fingerbench) fingerbench=$2; shift 2 ;;
    --cache) cache=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$test_emu" ] || { echo "run.sh: --test-emu must name the built test_emu binary" >&2; exit 2; }
[ -x "$fingerbench" ] || { echo "run.sh: --fingerbench must name the built fingerbench" >&2; exit 2; }
test_emu=$(readlink -f "$test_emu")
fingerbench=$(readlink -f "$fingerbench")
cache=${cache:-$(dirname "$(dirname "$test_emu")")/qemu-cache}
mkdir -p "$cache"

skip() {
  echo "================================================================" >&2
  echo "SKIPPED kernel-CAN test: $*" >&2
  echo "================================================================" >&2
  exit 77
}

started=$(date +%s.%N)
elapsed() { awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }

# ---- 1. a vcan on this kernel: run directly ---------------------------------------------------
if ip link show vcan0 >/dev/null 2>&1 || ip link add dev vcan0 type vcan 2>/dev/null; then
  ip link set vcan0 up 2>/dev/null || true
  echo "run.sh: this kernel has vcan: running on vcan0 directly"
  rc=0
  FINGERBENCH_DATA_DIR=$source_dir sh "$here/guest-test.sh" "$test_emu" "$fingerbench" vcan0 \
    "$source_dir" || rc=$?
  echo "run.sh: direct vcan run: rc $rc, wall $(elapsed) s"
  exit "$rc"
fi
echo "run.sh: no vcan on this kernel ($(uname -r)): booting Debian's kernel under qemu (tcg)"

# ---- 2. tools ---------------------------------------------------------------------------------
missing=()
command -v qemu-system-x86_64 >/dev/null || missing+=(qemu-system-x86)
busybox=""
for b in /bin/busybox /usr/bin/busybox; do
  if [ -x "$b" ] && ! ldd "$b" >/dev/null 2>&1; then busybox=$b; break; fi  # static only
done
[ -n "$busybox" ] || missing+=(busybox-static)
command -v cpio >/dev/null || missing+=(cpio)
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && apt-get install -y --no-install-recommends "${missing[@]}" >&2; then
    busybox=/bin/busybox
  else
    skip "missing ${missing[*]} and cannot install them with apt-get"
  fi
fi

# ---- 3. kernel + the four CAN modules, cached ---------------------------------------------------
kdir=""
for d in "$cache"/kernel-*; do [ -f "$d/vmlinuz" ] && [ -f "$d/modules/vcan.ko" ] && kdir=$d; done
if [ -z "$kdir" ]; then
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ { print $2; exit }')
  [ -n "$pkg" ] || skip "no kernel cached in $cache and apt-cache knows no linux-image-amd64"
  if ! ls "$cache/${pkg}"_*.deb >/dev/null 2>&1; then
    echo "run.sh: downloading $pkg (about 70 MB, once) into $cache"
    (cd "$cache" && apt-get download "$pkg" >&2) ||
      skip "no kernel cached in $cache and 'apt-get download $pkg' failed (no network?)"
  fi
  deb=$(ls "$cache/${pkg}"_*.deb | head -1)
  ver=${pkg#linux-image-}
  tmp=$(mktemp -d "$cache/extract.XXXXXX")
  dpkg-deb -x "$deb" "$tmp"
  kdir=$cache/kernel-$ver
  mkdir -p "$kdir.tmp/modules"
  cp "$tmp/boot/vmlinuz-$ver" "$kdir.tmp/vmlinuz"
  mods=$tmp/lib/modules/$ver/kernel
  for m in net/can/can net/can/can-raw drivers/net/can/dev/can-dev drivers/net/can/vcan; do
    src=$(ls "$mods/$m".ko* | head -1)
    case "$src" in
      *.xz) xz -dc "$src" >"$kdir.tmp/modules/$(basename "$m").ko" ;;
      *.zst) zstd -qdc "$src" >"$kdir.tmp/modules/$(basename "$m").ko" ;;
      *) cp "$src" "$kdir.tmp/modules/$(basename "$m").ko" ;;
    esac
  done
  rm -rf "$tmp" "$deb"
  rm -rf "$kdir" && mv "$kdir.tmp" "$kdir"
fi
# QEMU boots the uncompressed ELF kernel directly (PVH), which saves the in-guest decompression:
# find the compressed payload inside the bzImage once (as the kernel's extract-vmlinux does).
if [ ! -f "$kdir/vmlinux" ]; then
  /usr/bin/python3 - "$kdir/vmlinuz" "$kdir/vmlinux" <<'EOF' || true
import lzma, sys, zlib
data = open(sys.argv[1], "rb").read()
out = None
for magic, unpack in ((b"\xfd7zXZ\x00", lambda b: lzma.LZMADecompressor().decompress(b)),
                      (b"\x1f\x8b\x08", lambda b: zlib.decompressobj(31).decompress(b))):
    at = data.find(magic)
    while at >= 0 and out is None:
        try:
            blob = unpack(data[at:])
            if blob[:4] == b"\x7fELF":
                out = blob
        except Exception:
            pass
        at = data.find(magic, at + 1)
if out is not None:
    open(sys.argv[2] + ".tmp", "wb").write(out)
    import os; os.rename(sys.argv[2] + ".tmp", sys.argv[2])
EOF
fi
kernel=$kdir/vmlinuz
[ -f "$kdir/vmlinux" ] && kernel=$kdir/vmlinux

# ---- 4. the initramfs -------------------------------------------------------------------------
work=$(mktemp -d "${TMPDIR:-/tmp}/qemu-can.XXXXXX")
trap 'rm -rf "$work"' EXIT
root=$work/root
mkdir -p "$root"/{bin,dev,proc,sys,tmp,modules,data}
cp "$busybox" "$root/bin/busybox"
cp "$kdir"/modules/*.ko "$root/modules/"
cp "$test_emu" "$root/bin/test_emu"
cp "$fingerbench" "$root/bin/fingerbench"
cp "$here/init" "$root/init"
cp "$here/guest-test.sh" "$root/guest-test.sh"
chmod +x "$root/init"
cp -r "$source_dir/scenarios" "$root/data/scenarios"
cp -r "$source_dir/objects/data" "$root/data/objects"
# Shared libraries at the paths ldd reports, and the loader.
for bin in "$test_emu" "$fingerbench"; do
  ldd "$bin" | awk '/=> \// { print $3 } /^\t\/[^ ]+ \(/ { print $1 }'
done | sort -u | while read -r lib; do
  mkdir -p "$root$(dirname "$lib")"
  cp -L "$lib" "$root$lib"
done
[ -f "$root/lib64/ld-linux-x86-64.so.2" ] || { mkdir -p "$root/lib64"; cp -L /lib64/ld-linux-x86-64.so.2 "$root/lib64/"; }
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1 >"$work/initrd.gz")
echo "run.sh: initramfs $(du -h "$work/initrd.gz" | cut -f1), kernel $(basename "$kdir") ($(basename "$kernel"))"

# ---- 5. boot, run, parse ------------------------------------------------------------------------
log=$work/serial.log
qemu_rc=0
timeout "$timeout_s" qemu-system-x86_64 -accel tcg -m 1024 -smp 2 -nographic -no-reboot -nic none \
  -kernel "$kernel" -initrd "$work/initrd.gz" \
  -append "console=ttyS0 panic=-1 quiet" </dev/null >"$log" 2>&1 || qemu_rc=$?
tr -d '\r' <"$log" | sed 's/\x1b\[[0-9;?]*[a-zA-Z]//g' >"$log.txt"
cat "$log.txt"
line=$(grep -a 'GUEST-EXIT-CODE:' "$log.txt" | tail -1 || true)
if [ -z "$line" ]; then
  if [ "$qemu_rc" = 124 ]; then
    echo "run.sh: FAIL: qemu timed out after ${timeout_s} s (wall $(elapsed) s)" >&2
  else
    echo "run.sh: FAIL: the guest ended without GUEST-EXIT-CODE (kernel panic? qemu rc $qemu_rc)" >&2
  fi
  exit 1
fi
rc=${line##*GUEST-EXIT-CODE: }
rc=${rc%% *}
echo "run.sh: guest rc $rc, wall $(elapsed) s (boot + tests + power-off)"
[ "$rc" = 0 ] || exit 1
exit 0
