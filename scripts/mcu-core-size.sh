#!/usr/bin/env bash
# Code size of the core on a Cortex-M0+: for each feature set of
# tests/feature_sets/feature_sets.hpp, build_frame + render_band compiled with
# arm-none-eabi-g++ -Os, linked with section GC from an entry that calls them,
# and the .text the link keeps (code only: tables are .rodata). The part of
# it that is compiler run-time helpers (libgcc: 64-bit division, shifts) and
# libc (memcpy, memset) is printed beside it.
#
#   scripts/mcu-core-size.sh [-v] [SET...]   (-v: the 16 largest functions per set)
#
# Needs gcc-arm-none-eabi and libstdc++-arm-none-eabi-newlib (scripts/deps.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
verbose=0
if [ "${1:-}" = "-v" ]; then verbose=1; shift; fi
sets=("$@")
[ ${#sets[@]} -gt 0 ] || sets=(flat_only gouraud_only phong_blinn flat_triangles gouraud_triangles flat_triangles_no_depth)
for tool in arm-none-eabi-g++ arm-none-eabi-size arm-none-eabi-nm; do
  command -v "$tool" >/dev/null || { echo "error: $tool not found: run scripts/deps.sh (gcc-arm-none-eabi)" >&2; exit 3; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags=(-std=c++20 -mcpu=cortex-m0plus -mthumb -Os -ffunction-sections -fdata-sections
       -fno-exceptions -fno-rtti -ffreestanding -I"$root/core/include" -I"$root/tests/feature_sets")
printf '%-18s %8s %8s %8s\n' "feature set" ".text" "helpers" "core"
for set in "${sets[@]}"; do
  elf="$work/$set.elf"
  arm-none-eabi-g++ "${flags[@]}" -DSCANSHADE_SIZE_SET="$set" -c "$root/tests/feature_sets/mcu_core_size.cpp" -o "$work/$set.o"
  arm-none-eabi-g++ -mcpu=cortex-m0plus -mthumb -nostartfiles --specs=nano.specs -Wl,--gc-sections -Wl,-e,_start \
    "$work/$set.o" -o "$elf"
  text=$(arm-none-eabi-size -A "$elf" | awk '$1 == ".text" { print $2 }')
  # helpers: the functions that come from libgcc and libc, not from the core's object,
  # each counted once (libgcc gives some two names at one address: __aeabi_lmul, __muldi3)
  arm-none-eabi-nm --defined-only "$work/$set.o" | awk '{ print $3 }' | sort -u > "$work/own"
  helpers=$(arm-none-eabi-nm -S -t d --size-sort "$elf" | awk '$3 ~ /^[tTwW]$/ { print $4, $1, $2 + 0 }' |
            sort -k1,1 | join -v1 - "$work/own" | sort -u -k2,2 | awk '{ s += $3 } END { print s + 0 }')
  printf '%-18s %8d %8d %8d\n' "$set" "$text" "$helpers" "$((text - helpers))"
  if [ "$verbose" = 1 ]; then
    arm-none-eabi-nm -C -S -t d --size-sort "$elf" | awk '$3 ~ /^[tTwW]$/' | tail -16 |
      awk '{ size = $2 + 0; $1 = $2 = $3 = ""; printf "    %6d %s\n", size, substr($0, 4) }'
  fi
done
