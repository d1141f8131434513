#!/usr/bin/env bash
# Builds the web page (web/): the host facade and the fixed-point core
# compiled to WebAssembly with Debian's emscripten, into build/web/
# (index.html, scanshade.js, scanshade.wasm). Installs emscripten and, for
# the page's test (tests/test_web_page.cpp), chromium and playwright-core
# when they are missing; SCANSHADE_WEB_NO_INSTALL=1 skips the installs.
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/web
if [ "${SCANSHADE_WEB_NO_INSTALL:-0}" != 1 ]; then
  missing=()
  for p in emscripten chromium; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]} (large: a few minutes)" >&2
    sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
    export DEBIAN_FRONTEND=noninteractive
    $sudo_cmd apt-get update -qq
    $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
  # the page test drives chromium through playwright-core (no browser download: it uses /usr/bin/chromium)
  if [ ! -d build/web-tools/node_modules/playwright-core ] && command -v npm >/dev/null; then
    mkdir -p build/web-tools
    npm install --prefix build/web-tools --no-audit --no-fund --silent playwright-core@1 >/dev/null
  fi
fi
command -v emcc >/dev/null || { echo "error: emcc not found: apt-get install emscripten" >&2; exit 2; }
# Debian's emscripten reads its JavaScript tools (acorn) from Debian's node
# modules; a node from elsewhere does not look there by itself.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
mkdir -p "$out/include"
# glm is header-only: the Debian headers, without the rest of /usr/include
ln -sfn /usr/include/glm "$out/include/glm"
# the parts of the sim libraries the page needs (no TOML/OBJ loading, no report)
sources=(web/scanshade_web.cpp sim/render/src/frame_renderer.cpp sim/quantise/src/quantise.cpp
         sim/render/src/frame_image.cpp sim/scene/src/primitives.cpp sim/scene/src/mesh_build.cpp
         sim/scene/src/polygon_split.cpp sim/reference/src/reference.cpp)
# every sim library's headers (one include/ per folder, as in sim/CMakeLists.txt)
includes=(-Icore/include)
for d in sim/*/include; do includes+=("-I$d"); done
emcc -std=c++20 -O2 -Wall -Wextra -Werror "${includes[@]}" -I"$out/include" \
  "${sources[@]}" -o "$out/scanshade.js" \
  -sMODULARIZE=1 -sEXPORT_NAME=createScanshade -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web \
  -sEXPORTED_FUNCTIONS=_scanshade_configure,_scanshade_render,_scanshade_pixels,_scanshade_width,_scanshade_height \
  -sEXPORTED_RUNTIME_METHODS=HEAPU8
cp web/index.html "$out/index.html"
echo "built $out/index.html (serve it: cd $out && python3 -m http.server 8000, then open http://localhost:8000/)" >&2
