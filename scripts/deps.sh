#!/usr/bin/env bash
# Install every system package the project needs (Debian 12). Idempotent:
# when all packages are already installed it does nothing and never calls apt.
set -euo pipefail

PKGS=(
  build-essential pkg-config
  libompl-dev libeigen3-dev libccd-dev libode-dev libyaml-cpp-dev
  # OMPL's ompl.pc names these .so files but libompl-dev does not pull them in
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  liblcm-dev liblcm-bin liblcm-java default-jdk-headless
  # lcm.pc requires glib-2.0
  libglib2.0-dev
  # vcan harness: a VM with Debian's own kernel and a busybox initramfs
  qemu-system-x86 busybox-static can-utils cpio xz-utils kmod iproute2 util-linux
  # python venv for cantools (DBC cross-check) and plotting tools
  python3 python3-venv
  # tools/viz: lcm-spy's charts, lcm-spy under Xvfb in the tests, screenshots (import)
  libjchart2d-java xvfb imagemagick
  # lcm-spy is a Swing program: the full JRE (AWT/X11), and a font
  default-jre fonts-dejavu-core
  # libFuzzer targets (tests/fuzz: clang + its fuzzer runtime) and valgrind memcheck
  clang libclang-rt-14-dev valgrind
  # tools/viz: the replay page's test (tests/viz/test_viewer.sh), headless with SwiftShader WebGL
  chromium
  # bench (make bench): cyclictest as the machine's own wake-up latency limit
  rt-tests
  # bench: ompl_benchmark_statistics (reads the planner bench's OMPL log format)
  ompl-demos
)

missing=()
for p in "${PKGS[@]}"; do
  [[ "$p" == \#* ]] && continue
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PKGS[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "deps: not root and no sudo; install these by hand: ${missing[*]}" >&2; exit 1
  fi
fi
echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "deps: done"
