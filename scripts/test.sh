#!/usr/bin/env bash
# Builds and runs every test: the CI preset (warnings as errors), then the
# whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer
# (trapping on signed overflow). Installs missing Debian packages first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
jobs=$(nproc)
cmake --preset ci >/dev/null
cmake --build --preset ci -j"$jobs"
ctest --preset ci -j"$jobs"
# The libgpiod v2 backend, which Debian 12 cannot build, against the 2.x header.
bash scripts/check-gpiod-v2.sh
if [ "${SCANSHADE_SKIP_SANITIZE:-0}" != 1 ]; then
  cmake --preset sanitize >/dev/null
  cmake --build --preset sanitize -j"$jobs"
  ctest --preset sanitize -j"$jobs"
fi
# libFuzzer targets of the scene and OBJ loaders, briefly (scripts/fuzz.sh).
if [ "${SCANSHADE_SKIP_FUZZ:-0}" != 1 ]; then
  FUZZ_SECONDS=30 bash scripts/fuzz.sh
fi
