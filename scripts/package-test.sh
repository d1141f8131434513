#!/usr/bin/env bash
# The amd64 Debian package in a clean Debian 12 root: builds it
# (cmake --workflow --preset package: build/package/scanshade_<version>_amd64.deb),
# makes a minimal bookworm root with mmdebstrap (cached as a tarball), unpacks
# it afresh, and runs in it, chrooted, the commands of README.md's Raspberry
# Pi section (the block between the "pi-steps" markers) except the lines
# marked "# on the Pi": apt-get install of the package, the configuration
# from the installed example, scanshade-fw --display sim and scanshade-sim
# render from their installed paths. Then checks the pictures they wrote and
# the installed files. Installs what is missing (mmdebstrap, dpkg-dev) on a
# Debian 12 x86-64 host, as root or with sudo (mmdebstrap and chroot need root).
#
#   SCANSHADE_PKG_CACHE  the cached root and the .debs apt fetched into it
#                        (default /var/cache/scanshade-package-test)
#   SCANSHADE_MIRROR     Debian mirror (default http://deb.debian.org/debian)
# Prints PASS:/FAIL: lines; exits 0 only when everything passed.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
CACHE=${SCANSHADE_PKG_CACHE:-/var/cache/scanshade-package-test}
MIRROR=${SCANSHADE_MIRROR:-http://deb.debian.org/debian}
export DEBIAN_FRONTEND=noninteractive LC_ALL=C
SUDO=; [ "$(id -u)" = 0 ] || SUDO=sudo
T0=$(date +%s)
step() { echo "== $* ($(($(date +%s) - T0)) s)"; }
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: setup: $*" >&2; exit 1; }

bash scripts/deps.sh
need=()
for p in mmdebstrap dpkg-dev; do
  [[ $(dpkg-query -W -f='${Status}' "$p" 2>/dev/null) == *"ok installed"* ]] || need+=("$p")
done
if ((${#need[@]})); then
  step "apt-get install ${need[*]}"
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
  $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

# ---- 1. the package ---------------------------------------------------------
step "cmake --workflow --preset package"
mkdir -p build
rm -f build/package/scanshade*.deb
CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)} \
  cmake --workflow --preset package >build/package.log 2>&1 || { tail -n 40 build/package.log; die "building the package failed (build/package.log)"; }
debs=(build/package/scanshade*_amd64.deb)
[ -f "${debs[0]}" ] || die "no build/package/scanshade*_amd64.deb"
DEB=${debs[0]}
echo "package: $DEB"
dpkg-deb -f "$DEB" Package Version Architecture Depends

# ---- 2. a clean Debian 12 root (the tarball is cached) -----------------------
$SUDO mkdir -p "$CACHE/archives/partial"
ROOT_TAR=$CACHE/bookworm-apt-sudo.tar
if [ ! -s "$ROOT_TAR" ]; then
  step "mmdebstrap bookworm (variant apt, plus sudo)"
  $SUDO mmdebstrap --quiet --format=tar --variant=apt --include=sudo bookworm "$ROOT_TAR.tmp" "$MIRROR" ||
    die "mmdebstrap failed"
  $SUDO mv "$ROOT_TAR.tmp" "$ROOT_TAR"
fi
R=$(mktemp -d /tmp/scanshade-pkgroot.XXXXXX)
cleanup() {
  for m in var/cache/apt/archives dev/pts dev proc; do
    mountpoint -q "$R/$m" && $SUDO umount "$R/$m"
  done
  $SUDO rm -rf --one-file-system "$R"
}
trap cleanup EXIT
step "unpacking the root into $R"
$SUDO tar -xf "$ROOT_TAR" -C "$R"
$SUDO mount -t proc proc "$R/proc"
$SUDO mount --bind /dev "$R/dev"
$SUDO mount --bind /dev/pts "$R/dev/pts"
$SUDO mount --bind "$CACHE/archives" "$R/var/cache/apt/archives"  # downloads kept between runs
$SUDO cp /etc/resolv.conf "$R/etc/resolv.conf"
$SUDO cp "$DEB" "$R/root/"

# ---- 3. README's steps, in the root ----------------------------------------
# The block between <!-- pi-steps --> and <!-- /pi-steps -->, without the
# lines that need the board.
steps=$(sed -n '/^<!-- pi-steps -->$/,/^<!-- \/pi-steps -->$/p' README.md | sed -n '/^```sh$/,/^```$/p' |
  grep -v '^```' | grep -v '# on the Pi$' || true)
[ -n "$steps" ] || die "README.md has no pi-steps block"
printf 'set -euxo pipefail\ncd /root\n%s\n' "$steps" | $SUDO tee "$R/root/pi-steps.sh" >/dev/null
step "README.md's Raspberry Pi steps in the clean root"
if $SUDO chroot "$R" /usr/bin/env -i HOME=/root USER=root LC_ALL=C DEBIAN_FRONTEND=noninteractive \
     PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin bash /root/pi-steps.sh \
     >build/package-steps.log 2>&1; then
  pass "README.md's steps ran ($(grep -c . <<<"$steps") lines, log build/package-steps.log)"
else
  tail -n 30 build/package-steps.log
  fail "README.md's steps (log build/package-steps.log)"
fi

# ---- 4. what they left ------------------------------------------------------
png() {  # png FILE WHAT: a PNG of the given size
  local f=$R$1
  if [ -s "$f" ] && [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; then
    local wh; wh=$(od -An -j16 -N8 -tu1 "$f" | awk '{print $3 * 256 + $4 "x" $7 * 256 + $8}')
    if [ -z "${3:-}" ] || [ "$wh" = "$3" ]; then pass "$2: $1 ($wh, $(stat -c %s "$f") bytes)"
    else fail "$2: $1 is $wh, not $3"; fi
  else fail "$2: $1 is missing or not a PNG"; fi
}
for f in /usr/bin/scanshade-fw /usr/bin/scanshade-sim /usr/lib/systemd/system/scanshade-fw.service \
         /etc/scanshade/scanshade-fw.toml.example /usr/share/scanshade/presets/st7789-240x240-hat.toml \
         /usr/share/scanshade/scenes/bench-sphere.toml; do
  if $SUDO chroot "$R" dpkg -S "$f" >/dev/null 2>&1; then pass "installed by the package: $f"
  else fail "not installed by the package: $f"; fi
done
shopt -s nullglob
frames=("$R"/tmp/scanshade-check/*.png)
[ ${#frames[@]} -gt 0 ] && png "${frames[-1]#"$R"}" "scanshade-fw --display sim, last frame" 240x240 ||
  fail "scanshade-fw --display sim wrote no frame into /tmp/scanshade-check"
png /tmp/torus.png "scanshade-sim render"
for g in spi gpio; do
  $SUDO chroot "$R" getent group "$g" >/dev/null && pass "group $g exists" || fail "no group $g"
done

echo "timings: total $(($(date +%s) - T0)) s"
if [ "$fails" = 0 ]; then echo "package-test: PASS"; exit 0; fi
echo "package-test: FAIL ($fails)"
exit 1
