#!/bin/sh
# The error-against-time picture of the README: builds the release preset,
# runs the report over scenes/*.toml as JSON (docs/error-time.json), draws
# docs/error-time.svg from it (scripts/plot-error-time.py: per scene, the
# error against ideal per-pixel Phong of flat, Gouraud, exact and fast Phong
# against ms per frame with the Pareto front, and the implementation's error
# against its own model) and converts it to docs/error-time.png
# (rsvg-convert, librsvg2-bin; scripts/deps.sh installs it). Every figure
# comes from this run. Does not touch docs/accuracy.md.
set -eu
cd "$(dirname "$0")/.."
jobs="${JOBS:-2}"
cmake --preset release >/dev/null
cmake --build build/release --target scanshade-sim -j"$jobs"
mkdir -p docs
tmp="docs/.error-time.json.tmp$$"
build/release/sim/scanshade-sim report scenes/*.toml --json > "$tmp"
mv "$tmp" docs/error-time.json
python3 scripts/plot-error-time.py docs/error-time.json docs/error-time.svg
rsvg-convert -b white -o docs/.error-time.png.tmp docs/error-time.svg
mv docs/.error-time.png.tmp docs/error-time.png
echo "wrote docs/error-time.json, docs/error-time.svg and docs/error-time.png"
