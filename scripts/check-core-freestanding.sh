#!/usr/bin/env bash
# Every core header compiles alone for a Cortex-M0+ (arm-none-eabi-g++
# -ffreestanding -fno-exceptions -fno-rtti) and includes, directly or not,
# only what GCC 12's freestanding libstdc++ provides: each header's include
# list (-M) is checked against the closure of the freestanding headers, so an
# <array> or <algorithm> (hosted) is named. A static frame_work and the core's
# tables must need no static constructor (no _GLOBAL__sub_I, no .init_array).
# Exit 77 (ctest SKIP_RETURN_CODE) when the cross compiler is absent.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cxx=${ARM_CXX:-arm-none-eabi-g++}
if ! command -v "$cxx" >/dev/null 2>&1; then
  echo "skipped: $cxx not found (scripts/deps.sh installs gcc-arm-none-eabi)" >&2
  exit 77
fi
flags=(-ffreestanding -fno-exceptions -fno-rtti -std=c++20 -mcpu=cortex-m0plus -mthumb -Wall -Wextra -Werror)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# GCC 12's freestanding headers (libstdc++ manual, "Freestanding"; C++20 [compliance]).
freestanding=(cstddef cstdint climits cfloat cstdarg limits new typeinfo exception initializer_list
              type_traits atomic bit compare concepts coroutine source_location version)
for h in "${freestanding[@]}"; do echo "#include <$h>"; done > "$work/fs.cpp"
deps() { "$cxx" "${flags[@]}" -I"$root/core/include" -M "$1" | tr ' \\' '\n\n' | grep -v -e '^$' -e ':$' | sed 1d; }
deps "$work/fs.cpp" | xargs -n1 realpath | sort -u > "$work/allowed"

fail=0 count=0
for h in "$root"/core/include/scanshade/core/*.hpp; do
  name=${h#"$root/core/include/"}
  count=$((count + 1))
  printf '#include "%s"\n' "$name" > "$work/one.cpp"
  if ! "$cxx" "${flags[@]}" -I"$root/core/include" -fsyntax-only "$work/one.cpp" 2> "$work/err"; then
    echo "FAIL $name: does not compile freestanding:" >&2
    head -20 "$work/err" >&2
    fail=1
    continue
  fi
  hosted=$(deps "$work/one.cpp" | xargs -n1 realpath | grep -v "^$root/core/include/" | sort -u |
           comm -23 - "$work/allowed" || true)
  if [ -n "$hosted" ]; then
    echo "FAIL $name: pulls in headers outside the freestanding library:" \
         "$(echo "$hosted" | grep -v -e /bits/ -e /debug/ | xargs -n1 basename | tr '\n' ' ')" \
         "($(echo "$hosted" | wc -l) files in all)" >&2
    fail=1
  fi
done

# No static constructors: a static frame_work, and every header's globals.
{
  for h in "$root"/core/include/scanshade/core/*.hpp; do printf '#include "%s"\n' "${h#"$root/core/include/"}"; done
  cat <<'CPP'
namespace {
constexpr scanshade::core::scene_limits limits{482, 960, 2880, 0, 0, 240, 240, 16};
scanshade::core::frame_work<limits> work;
}
scanshade::core::frame_memory frame_memory_of_static_work() { return work.memory(); }
CPP
} > "$work/statics.cpp"
if ! "$cxx" "${flags[@]}" -Os -I"$root/core/include" -c "$work/statics.cpp" -o "$work/statics.o" 2> "$work/err"; then
  echo "FAIL: a static frame_work does not compile:" >&2
  head -20 "$work/err" >&2
  exit 1
fi
nm_tool=${cxx%g++}nm objdump_tool=${cxx%g++}objdump
if "$nm_tool" "$work/statics.o" | grep -q _GLOBAL__sub_I || "$objdump_tool" -h "$work/statics.o" | grep -q init_array; then
  echo "FAIL: a static frame_work (or a core global) needs a static constructor:" >&2
  "$nm_tool" -C "$work/statics.o" | grep -i global >&2 || true
  fail=1
fi
[ "$fail" -eq 0 ] && echo "ok: $count core headers freestanding for $("$cxx" -dumpversion) (cortex-m0plus); no static constructors"
exit $fail
