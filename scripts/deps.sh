#!/usr/bin/env bash
# Installs the Debian 12 packages scanshade needs, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake pkg-config ccache libglm-dev libtomlplusplus-dev libtinyobjloader-dev
      libcli11-dev libpng-dev libgpiod-dev libgtest-dev libgmock-dev libbenchmark-dev
      clang libclang-rt-14-dev valgrind
      # scripts/mcu-core-size.sh: the core built for Cortex-M0+
      gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib
      # scripts/make-footprint.sh: the frame memory member by member (gdb reads the ELF's debug information)
      gdb
      # scripts/make-error-time-plot.sh: the PNG of the error-against-time plot
      librsvg2-bin python3
      # the live window (scanshade-sim view) and its tests: SDL2, a private X server, xdotool, xwd
      libsdl2-dev xvfb xdotool x11-apps
      # the bare-metal Cortex-M builds (cmake --workflow --preset mcu), the emulator that runs them and the
      # core's freestanding header check
      gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi libnewlib-dev libstdc++-arm-none-eabi-newlib
      libstdc++-arm-none-eabi-dev python3-unicorn)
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
