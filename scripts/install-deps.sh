#!/usr/bin/env bash
# Installs the Debian 12 packages fingerbench needs, only those that are missing (idempotent:
# a second run installs nothing and does not touch the network). Run as root or with sudo.
set -euo pipefail

# The one list of the project's system dependencies.
PACKAGES=(
  # build
  build-essential cmake pkg-config
  # libraries (Bullet in double precision comes with libbullet-dev as bullet-float64)
  libbullet-dev libbullet-extras-dev libeigen3-dev libfcl-dev libyaml-cpp-dev libsqlite3-dev
  nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libbenchmark-dev
  # plots of results
  python3-matplotlib
  # the browser tests (tests/browser: the replay page and the sweep report rendered in headless
  # Chromium, screenshots read with PIL) and three.js, inlined by `fingerbench view`
  libjs-three chromium python3-pil
  # libFuzzer
  clang
  # the kernel-CAN test: a guest kernel booted under QEMU with a busybox initramfs
  qemu-system-x86 busybox-static cpio
  # the Slurm test (tests/slurm/run.sh): munged, slurmctld, slurmd and the client commands
  slurm-wlm slurm-client munge
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages are installed"
  exit 0
fi

SUDO=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo)
  else
    echo "install-deps: missing packages (${missing[*]}) and not root; rerun as root" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
