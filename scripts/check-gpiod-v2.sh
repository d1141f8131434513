#!/usr/bin/env bash
# Compiles hal/src/gpiod_v2.cpp against the real libgpiod 2.x header. Debian 12
# ships only libgpiod 1.6, so the header is taken from Debian 13's libgpiod-dev
# package, downloaded into a private APT state (the system's sources and
# installed packages are not touched) and unpacked into a work folder.
# Exit 0: compiles cleanly; 1: compile errors; 0 with a note when the package
# cannot be downloaded (no network).
set -euo pipefail
cd "$(dirname "$0")/.."
work="${GPIOD_V2_WORK:-/tmp/scanshade-gpiod-v2}"
mkdir -p "$work/etc/sources.list.d" "$work/state/lists/partial" "$work/cache/archives/partial"
echo "deb http://deb.debian.org/debian trixie main" > "$work/etc/sources.list"
apt_opts=(-o Dir::Etc::sourcelist="$work/etc/sources.list" -o Dir::Etc::sourceparts="$work/etc/sources.list.d"
          -o Dir::State="$work/state" -o Dir::Cache="$work/cache" -o Dir::State::status=/var/lib/dpkg/status
          -o APT::Sandbox::User=root)
if [ ! -f "$work/include/gpiod.h" ]; then
  if ! (cd "$work" && apt-get "${apt_opts[@]}" update -qq && apt-get "${apt_opts[@]}" download libgpiod-dev) >/dev/null 2>&1; then
    echo "check-gpiod-v2: could not download libgpiod-dev 2.x; not checked" >&2
    exit 0
  fi
  rm -rf "$work/x" && dpkg-deb -x "$work"/libgpiod-dev_2*.deb "$work/x"
  mkdir -p "$work/include" && cp "$work/x/usr/include/gpiod.h" "$work/include/"
fi
version=$(grep -o 'libgpiod-dev_[^_]*' <<<"$(ls "$work"/libgpiod-dev_2*.deb 2>/dev/null)" | head -1 || true)
${CXX:-g++} -std=c++20 -fsyntax-only -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror \
  -I"$work/include" -Ihal/include -Ihal/src hal/src/gpiod_v2.cpp
echo "check-gpiod-v2: hal/src/gpiod_v2.cpp compiles against ${version:-libgpiod 2.x}"
