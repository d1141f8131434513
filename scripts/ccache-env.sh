# Sourced by scripts/test.sh and scripts/cross-test.sh (and usable by hand:
# `source scripts/ccache-env.sh`): every compiler the presets start goes
# through ccache, its cache kept outside the checkout, so that a later run -
# from this checkout or a clean clone at another path - recompiles only what
# changed. What is already set in the environment is kept.
#
#   CMAKE_{C,CXX}_COMPILER_LAUNCHER  ccache (read by cmake at a build
#                     directory's first configure only: an existing build/
#                     configured without it keeps compiling without it)
#   CCACHE_BASEDIR    the checkout: ccache hashes the paths under it relative
#                     to the build directory, so clones elsewhere hit
#   CCACHE_DIR        /var/cache/scanshade/ccache as root, else
#                     ${XDG_CACHE_HOME:-~/.cache}/scanshade/ccache; made with
#                     a 2 GB limit when new (the ci and the cross-armhf
#                     builds' objects took 19 MB of it, compressed)
# The debug builds (sanitize, fuzz) map the checkout's path out of their debug
# information (-fdebug-prefix-map in CMakePresets.json), which also keeps
# ccache's hash of the build directory the same from clone to clone.
scanshade_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export CMAKE_C_COMPILER_LAUNCHER=${CMAKE_C_COMPILER_LAUNCHER:-ccache}
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$scanshade_root}
if [ -z "${CCACHE_DIR:-}" ]; then
  if [ "$(id -u)" = 0 ]; then CCACHE_DIR=/var/cache/scanshade/ccache
  else CCACHE_DIR=${XDG_CACHE_HOME:-$HOME/.cache}/scanshade/ccache; fi
  export CCACHE_DIR
fi
if command -v ccache >/dev/null && [ ! -e "$CCACHE_DIR/ccache.conf" ]; then
  mkdir -p "$CCACHE_DIR" && ccache --max-size=2G >/dev/null
fi
unset scanshade_root
