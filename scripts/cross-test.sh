#!/usr/bin/env bash
# Cross builds for the boards: arm64 (aarch64-linux-gnu) and armhf
# (arm-linux-gnueabihf), each built with Debian's cross compiler against the
# target's libraries from Debian multiarch, and its whole test suite run
# under qemu-user (cmake --workflow --preset cross-<arch>). Installs what is
# missing on a Debian 12 x86-64 machine (root or sudo, apt-get).
#
# Usage: scripts/cross-test.sh [aarch64] [armhf]     (default: both)
#   SCANSHADE_CROSS_JOBS  build jobs (default nproc)
# Then checks that the eight-lane spans the aarch64 tests ran are NEON code
# (the lanes-against-scalar tests in test_span565 compare them bit for bit),
# and that the armhf binaries are ARMv7 (Debian armhf; Pi 2 and later).
set -euo pipefail
cd "$(dirname "$0")/.."
export DEBIAN_FRONTEND=noninteractive
arches=("$@"); [ ${#arches[@]} -gt 0 ] || arches=(aarch64 armhf)
jobs=${SCANSHADE_CROSS_JOBS:-$(nproc)}
SUDO=; [ "$(id -u)" = 0 ] || SUDO=sudo
T0=$(date +%s)

# The target libraries scanshade links or includes (all Multi-Arch: same, so
# they sit next to the amd64 ones); GLM and CLI11 are Architecture: all.
libs=(libpng-dev libgpiod-dev libgtest-dev libgmock-dev libbenchmark-dev libtomlplusplus-dev libtinyobjloader-dev)
need=(); foreign=()
installed() { [[ $(dpkg-query -W -f='${Status}' "$1" 2>/dev/null) == *"ok installed"* ]]; }
for p in qemu-user-static libglm-dev libcli11-dev pkg-config cmake ccache; do installed "$p" || need+=("$p"); done
for a in "${arches[@]}"; do
  case $a in
    aarch64) deb=arm64 triple=aarch64-linux-gnu ;;
    armhf) deb=armhf triple=arm-linux-gnueabihf ;;
    *) echo "error: unknown architecture $a (aarch64 or armhf)" >&2; exit 2 ;;
  esac
  installed "g++-$triple" || need+=("g++-$triple")
  dpkg --print-foreign-architectures | grep -qx "$deb" || foreign+=("$deb")
  for p in "${libs[@]}"; do installed "$p:$deb" || need+=("$p:$deb"); done
done
if [ ${#need[@]} -gt 0 ]; then
  for a in "${foreign[@]}"; do $SUDO dpkg --add-architecture "$a"; done
  echo "installing: ${need[*]}" >&2
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
  $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
T1=$(date +%s)
echo "cross-test: packages ready ($((T1 - T0)) s)"

# cmake --workflow takes no -j: the build and test steps read these.
export CMAKE_BUILD_PARALLEL_LEVEL=$jobs CTEST_PARALLEL_LEVEL=$jobs
# A cold cross build is most of this script's time; ccache (its cache kept
# outside the checkout, scripts/ccache-env.sh) makes a repeated one mostly
# links, from this checkout or a clone elsewhere.
source scripts/ccache-env.sh
mkdir -p build
for a in "${arches[@]}"; do
  t=$(date +%s)
  cmake --workflow --preset "cross-$a" >"build/cross-$a.log" 2>&1 ||
    { tail -n 60 "build/cross-$a.log"; echo "cross-test: FAIL: cross-$a (log: build/cross-$a.log)"; exit 1; }
  grep -E '^[0-9]+% tests passed' "build/cross-$a.log"
  echo "cross-test: cross-$a workflow passed ($(($(date +%s) - t)) s, log build/cross-$a.log)"
done

# What the tests above ran, checked on the binaries.
for a in "${arches[@]}"; do
  case $a in
    aarch64) triple=aarch64-linux-gnu ;;
    armhf) triple=arm-linux-gnueabihf ;;
  esac
  b=build/cross-$a
  if [ $a = aarch64 ]; then
    # The eight-lane spans are the default there, and NEON is on: the same
    # condition features.hpp tests, through the cross compiler.
    printf '%s\n' '#include "scanshade/core/features.hpp"' \
      '#if SCANSHADE_SPAN_LANES != 8 || !defined(__ARM_NEON)' '#error no eight-lane NEON spans' '#endif' |
      $triple-g++ -std=c++20 -Icore/include -fsyntax-only -x c++ - ||
      { echo "cross-test: FAIL: aarch64 builds without the eight-lane NEON spans"; exit 1; }
    # and test_span565 (eight lanes against the scalar loop, bit for bit)
    # ran NEON code: its eight-lane triangle kernel (features{..., 8})
    # works on the vector registers, the scalar one (features{..., 1}) not.
    counts=$($triple-objdump -d -C --no-show-raw-insn "$b/tests/test_span565" | awk '
      /^[0-9a-f]+ <.*>:$/ { lanes = ""; if ($0 ~ /draw_triangle_565</) lanes = ($0 ~ /, 8\}/) ? 8 : ($0 ~ /, 1\}/) ? 1 : ""; next }
      lanes != "" { all[lanes]++; if ($0 ~ /[ ,]v[0-9]+\.(16b|8b|8h|4h|4s|2s|2d)/) neon[lanes]++ }
      END { print neon[8] + 0, all[8] + 0, neon[1] + 0, all[1] + 0 }')
    read -r n8 all8 n1 all1 <<<"$counts"
    [ "$n8" -gt 0 ] && [ "$n1" -eq 0 ] ||
      { echo "cross-test: FAIL: test_span565's kernels: eight lanes $n8 NEON instructions, scalar $n1"; exit 1; }
    echo "cross-test: aarch64: SCANSHADE_SPAN_LANES 8 with __ARM_NEON; test_span565's eight-lane triangle kernel:" \
      "$n8 of $all8 instructions on NEON registers (the scalar one: $n1 of $all1)"
  else
    # Debian armhf is ARMv7-A: a Pi 2 or later. An ARMv6 core (Pi 1, Zero)
    # stops on an illegal instruction.
    arch=$(readelf -A "$b/firmware/scanshade-fw" | sed -n 's/^ *Tag_CPU_arch: //p')
    [ "$arch" = v7 ] || { echo "cross-test: FAIL: armhf scanshade-fw is $arch, not v7"; exit 1; }
    set +e
    qemu-arm-static -cpu arm1176 -L / "$b/firmware/scanshade-fw" --help >/dev/null 2>"$b/armv6.log"
    rc=$?
    set -e
    echo "cross-test: armhf: Tag_CPU_arch $arch; scanshade-fw on an ARMv6 core (qemu -cpu arm1176): exit $rc, $(grep -o 'Illegal instruction' "$b/armv6.log" | head -n1)"
  fi
  # The package's Depends name the package of every library the programs need.
  deb=$(ls "$b"/scanshade*.deb)
  deps=$(dpkg-deb -f "$deb" Depends)
  for bin in firmware/scanshade-fw sim/scanshade-sim; do
    for lib in $(readelf -d "$b/$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
      pkg=$(dpkg -S "*/$triple/$lib" 2>/dev/null | head -n1 | cut -d: -f1)
      [ -n "$pkg" ] || { echo "cross-test: FAIL: $lib ($bin): no package owns it"; exit 1; }
      [[ ", $deps," == *", $pkg "* || ", $deps," == *", $pkg,"* ]] ||
        { echo "cross-test: FAIL: $deb does not depend on $pkg ($lib, $bin)"; exit 1; }
    done
  done
  echo "cross-test: $deb: $(dpkg-deb -f "$deb" Architecture), Depends: $deps (covers every NEEDED library)"
done
echo "cross-test: PASS ($(($(date +%s) - T0)) s)"
