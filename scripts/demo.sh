#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine (installs what is missing),
# builds the two programs the demo runs (scanshade-sim, scanshade-fw; no test
# binaries) with the release preset, and renders every demo scene on the
# simulator: out/<scene>.png, plus frames through the simulated ST7789 panel
# in out/panel/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" --target scanshade-sim scanshade-fw
mkdir -p out
for scene in scenes/*.toml; do
  name=$(basename "$scene" .toml)
  ./build/release/sim/scanshade-sim render "$scene" --out "out/$name.png" --json
done
mkdir -p out/panel
./build/release/firmware/scanshade-fw --display sim --scene scenes/bench-sphere.toml --frames 30 \
  --out-dir out/panel --json
echo "pictures: $(pwd)/out/*.png (one per scene in scenes/)" >&2
echo "          $(pwd)/out/panel/ (scanshade-fw's frames through the simulated ST7789 panel)" >&2
