#!/bin/sh
# Builds the release preset, runs the error-against-run-time report over
# scenes/*.toml and writes docs/accuracy.md and docs/accuracy.svg. Nothing in
# those files is typed by hand: every figure comes from this run.
set -eu
cd "$(dirname "$0")/.."
jobs="${JOBS:-2}"
cmake --preset release >/dev/null
cmake --build build/release --target scanshade-sim -j"$jobs"
mkdir -p docs
build/release/sim/scanshade-sim report scenes/*.toml \
  --markdown docs/accuracy.md --plot docs/accuracy.svg \
  --command "scripts/make-accuracy-report.sh (release preset: build/release/sim/scanshade-sim report scenes/*.toml --markdown docs/accuracy.md --plot docs/accuracy.svg)"
echo "wrote docs/accuracy.md and docs/accuracy.svg"
