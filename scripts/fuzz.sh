#!/usr/bin/env bash
# Builds the libFuzzer targets (the "fuzz" preset: clang, ASan + UBSan) and
# runs each for a bounded time over its corpus in fuzz/corpus/. New inputs go
# to a scratch directory, so the repository's corpus is left alone, unless
# FUZZ_MERGE=1: then whatever adds edge coverage is merged (edges only, so
# the corpus stays small) back into
# fuzz/corpus/<target>/. Exits non-zero when a target crashes, reports a
# sanitizer error, throws something other than input_error, or hangs.
#
#   FUZZ_SECONDS   seconds per target (default 60)
#   FUZZ_TARGETS   which targets (default "scene obj")
#   FUZZ_JOBS      build jobs (default 2)
#   FUZZ_MERGE=1   merge new coverage into fuzz/corpus/
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
targets=${FUZZ_TARGETS:-scene obj}
jobs=${FUZZ_JOBS:-2}

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j"$jobs"

work=$(mktemp -d "${TMPDIR:-/tmp}/scanshade-fuzz-run-XXXXXX")
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

# The targets run side by side (each libFuzzer process is one thread), each
# for FUZZ_SECONDS; their reports are printed in order once all have ended.
fuzz_one() {
  local t=$1 bin=build/fuzz/fuzz/fuzz_$1 corpus=fuzz/corpus/$1 new=$work/$1 artifacts=build/fuzz/artifacts/$1/
  mkdir -p "$new" "$artifacts"
  "$bin" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$artifacts" -dict="fuzz/$t.dict" \
    "$new" "$corpus" >"$work/$t.log" 2>&1
}
pids=()
for t in $targets; do
  fuzz_one "$t" & pids+=($!)
done
status=0
i=0
for t in $targets; do
  artifacts=build/fuzz/artifacts/$t/
  rc=0; wait "${pids[$i]}" || rc=$?; i=$((i + 1))
  echo "== fuzz_$t: ${seconds}s over fuzz/corpus/$t"
  grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|^stat::(number_of_executed_units|peak_rss_mb)' "$work/$t.log" || true
  if [ "$rc" -ne 0 ]; then
    echo "fuzz_$t: FAILED (exit $rc; reproducer in $artifacts; log tail below)" >&2
    tail -n 60 "$work/$t.log" >&2
    status=1
    continue
  fi
  if [ "${FUZZ_MERGE:-0}" = 1 ]; then
    echo "== fuzz_$t: merging new coverage into fuzz/corpus/$t"
    "build/fuzz/fuzz/fuzz_$t" -merge=1 -use_counters=0 -max_len=8192 -timeout=10 "fuzz/corpus/$t" "$work/$t" 2>&1 |
      grep -E 'MERGE-OUTER: [0-9]+ new files' || true
  fi
done
exit $status
