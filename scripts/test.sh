#!/usr/bin/env bash
# Builds and runs every test: the CI preset (warnings as errors), then the
# whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer
# (trapping on signed overflow), the fuzzers briefly, the firmware against a
# real kernel under qemu (scripts/kernel-vm-test.sh), the arm64 cross build
# under qemu-user (scripts/cross-test.sh; armhf too with
# SCANSHADE_CROSS_ARMHF=1), the amd64 package installed in a clean Debian 12
# root (scripts/package-test.sh), and the bare-metal Cortex-M0+/M4 ELFs of
# scenes/mcu run in Unicorn against the host render (cmake --workflow --preset mcu).
# Installs missing Debian packages first. SCANSHADE_SKIP_{SANITIZE,FUZZ,KERNEL_VM,CROSS,PACKAGE,MCU}=1
# leave a part out. Prints each part's wall time at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
jobs=$(nproc)
times=()
t=$(date +%s)
lap() { times+=("$1 $(($(date +%s) - t)) s"); t=$(date +%s); }
cmake --preset ci >/dev/null
cmake --build --preset ci -j"$jobs"
# The web page (emscripten, chromium: installed by the script when missing),
# for tests/test_web_page.cpp; SCANSHADE_SKIP_WEB=1 leaves it out (that test then skips).
if [ "${SCANSHADE_SKIP_WEB:-0}" != 1 ]; then
  bash scripts/build-web.sh
fi
ctest --preset ci -j"$jobs"
# The libgpiod v2 backend, which Debian 12 cannot build, against the 2.x header.
bash scripts/check-gpiod-v2.sh
lap ci
if [ "${SCANSHADE_SKIP_SANITIZE:-0}" != 1 ]; then
  cmake --preset sanitize >/dev/null
  cmake --build --preset sanitize -j"$jobs"
  ctest --preset sanitize -j"$jobs"
  lap sanitize
fi
# libFuzzer targets of the scene and OBJ loaders, briefly (scripts/fuzz.sh).
if [ "${SCANSHADE_SKIP_FUZZ:-0}" != 1 ]; then
  FUZZ_SECONDS=30 bash scripts/fuzz.sh
  lap fuzz
fi
# spidev + libgpiod against a real kernel, with the CI build's firmware; the
# kernel packages and modules are cached in SCANSHADE_KVM_DIR.
if [ "${SCANSHADE_SKIP_KERNEL_VM:-0}" != 1 ]; then
  SCANSHADE_FW=$(pwd)/build/ci/firmware/scanshade-fw \
    SCANSHADE_KVM_DIR=${SCANSHADE_KVM_DIR:-/var/cache/scanshade-kvm} bash scripts/kernel-vm-test.sh
  lap kernel-vm
fi
# The arm64 cross build (the NEON spans), every test under qemu-user, and
# its .deb (scripts/cross-test.sh; ccache keeps repeated runs short). armhf
# too with SCANSHADE_CROSS_ARMHF=1: from cold both do not fit CI's 45 minutes
# (measured on a loaded 2-core machine, -j2: arm64 build 17.7 min + tests
# 5.2 min, armhf build 16.2 min + tests 7.0 min).
if [ "${SCANSHADE_SKIP_CROSS:-0}" != 1 ]; then
  cross=(aarch64)
  if [ "${SCANSHADE_CROSS_ARMHF:-0}" = 1 ]; then cross+=(armhf); fi
  bash scripts/cross-test.sh "${cross[@]}"
  lap cross
fi
if [ "${SCANSHADE_SKIP_PACKAGE:-0}" != 1 ]; then
  bash scripts/package-test.sh
  lap package
fi
# Every scene of scenes/mcu baked and built for Cortex-M0+ and Cortex-M4, each
# ELF run in Unicorn and compared bit for bit with scanshade-sim render.
if [ "${SCANSHADE_SKIP_MCU:-0}" != 1 ]; then
  cmake --workflow --preset mcu
  lap mcu
fi
(IFS=,; echo "test.sh: wall time per part: ${times[*]}" >&2)
