#!/bin/sh
# Regenerates tests/data/golden/*.png from scenes/*.toml with the current
# fixed-point core. Only for an intended numeric change: review the new
# images (and say why they changed in the commit) before committing them.
#   scripts/update-goldens.sh [preset]     (default preset: default)
set -eu
cd "$(dirname "$0")/.."
preset="${1:-default}"
cmake --preset "$preset" >/dev/null
cmake --build "build/$preset" --target test_render_golden -j2
rm -f tests/data/golden/*.png
SCANSHADE_UPDATE_GOLDENS=1 "build/$preset/tests/test_render_golden" --gtest_filter='Scenes/*'
git status --short tests/data/golden
