#!/usr/bin/env bash
# Builds and runs every test: the CI preset (warnings as errors), then the
# whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer
# (trapping on signed overflow), the fuzzers briefly, the firmware against a
# real kernel under qemu (scripts/kernel-vm-test.sh), the arm64
# and armhf cross builds under qemu-user (scripts/cross-test.sh), the amd64 package installed in a clean Debian 12
# root (scripts/package-test.sh), and the bare-metal Cortex-M0+/M4 ELFs of
# scenes/mcu run in Unicorn against the host render (cmake --workflow --preset mcu).
# Installs missing Debian packages first. SCANSHADE_SKIP_{SANITIZE,FUZZ,KERNEL_VM,CROSS,ARMHF,PACKAGE,MCU}=1
# leave a part out (SKIP_CROSS both cross builds, SKIP_ARMHF the armhf one).
# Every build goes through ccache, its cache outside the checkout
# (scripts/ccache-env.sh: /var/cache/scanshade/ccache as root), so a run after
# the first recompiles only what changed. Prints each part's wall time as it
# ends and all of them, with ccache's hits, at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
source scripts/ccache-env.sh
ccache --zero-stats >/dev/null
jobs=$(nproc)
times=()
# A part's wall time, and the processor time its programs used (this
# shell's children, user + system: /proc/PID/stat cutime + cstime):
# cpu/wall near the core count means the part kept every core busy, well
# below it means cores stood idle.
tick=$(getconf CLK_TCK)
cpu_s() { sed 's/^.*) //' "/proc/$$/stat" | awk -v t="$tick" '{ printf "%d", ($14 + $15) / t }'; }
t=$(date +%s) c=$(cpu_s)
lap() {
  local wall=$(($(date +%s) - t)) cpu=$(($(cpu_s) - c))
  times+=("$1 $wall s")
  echo "test.sh: $1: $wall s wall, $cpu s cpu ($(awk -v c="$cpu" -v w="$wall" 'BEGIN { printf "%.1f", w ? c / w : 0 }') cores), load $(cut -d' ' -f1-3 /proc/loadavg)" >&2
  t=$(date +%s) c=$(cpu_s)
}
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
# The arm64 (the NEON spans) and armhf cross builds, every test under
# qemu-user, and their .debs (scripts/cross-test.sh). From an empty compiler
# cache these two are most of the run; with the cache warm, their tests under
# qemu-user are.
if [ "${SCANSHADE_SKIP_CROSS:-0}" != 1 ]; then
  bash scripts/cross-test.sh aarch64
  lap cross-aarch64
  if [ "${SCANSHADE_SKIP_ARMHF:-0}" != 1 ]; then
    bash scripts/cross-test.sh armhf
    lap cross-armhf
  fi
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
echo "test.sh: ccache ($CCACHE_DIR): $(ccache --print-stats | awk -F'\t' '
  $1 == "direct_cache_hit" || $1 == "preprocessed_cache_hit" { hit += $2 }
  $1 == "cache_miss" { miss = $2 } END { print hit + 0 " hits, " miss + 0 " misses" }')" >&2
