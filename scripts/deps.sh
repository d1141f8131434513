#!/usr/bin/env bash
# Installs the Debian 12 packages scanshade needs, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake pkg-config libglm-dev libtomlplusplus-dev libtinyobjloader-dev
      libcli11-dev libpng-dev libgpiod-dev libgtest-dev libgmock-dev libbenchmark-dev
      clang libclang-rt-14-dev valgrind
      # scripts/mcu-core-size.sh: the core built for Cortex-M0+
      gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib
      # the live window (scanshade-sim view) and its tests: SDL2, a private X server, xdotool, xwd
      libsdl2-dev xvfb xdotool x11-apps
      # the core's freestanding header check (Cortex-M0+ cross compiler, newlib's libstdc++)
      gcc-arm-none-eabi libstdc++-arm-none-eabi-dev libnewlib-dev binutils-arm-none-eabi)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
