#!/usr/bin/env bash
# kernel-vm-test.sh: scanshade-fw's real display path (spidev + libgpiod v1)
# against a real Linux kernel under qemu, on a Debian 12 x86-64 host.
#
# Boots Debian's own kernel from a busybox initramfs with
#   - a gpio-sim bank labelled "scanshade-sim" (lines 0 D/C, 1 RESET, 2 backlight),
#   - tests/kernel-vm/spi-capture.c: an SPI controller (bus 2, /dev/spidev2.0)
#     that records every transfer with the D/C line's level at that moment,
# runs the host-built build/release/firmware/scanshade-fw in it (test pattern,
# scenes/bench-sphere.toml, a missing spidev, a busy GPIO line, SIGTERM) and
# compares the captured stream byte-for-byte with the --spi-log of the same
# run on `--display sim` on the host; checks the RESET/backlight levels and the
# clock of every transfer, and a second boot with an odd spidev.bufsiz.
# See docs/firmware.md, "Kernel VM test".
#
# Usage: scripts/kernel-vm-test.sh            (root, or sudo, for apt-get only)
#   SCANSHADE_KVM_DIR  work dir, cached between runs (default /tmp/scanshade-kvm)
#   SCANSHADE_FW       the binary under test (default build/release/firmware/scanshade-fw,
#                      built with the release preset when missing)
#   KVM_FRAMES         frames per scene (default 3)
#   KVM_TIMEOUT        seconds the VM may run (default 600)
#   KVM_ODD_BUFSIZ     spidev.bufsiz of a second boot (default 1001; 0: no second boot)
# Prints PASS:/FAIL: lines and a summary; exits 0 only when everything passed.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
W=${SCANSHADE_KVM_DIR:-/tmp/scanshade-kvm}
FW=${SCANSHADE_FW:-$REPO/build/release/firmware/scanshade-fw}
FRAMES=${KVM_FRAMES:-3}
TIMEOUT=${KVM_TIMEOUT:-600}
ODD=${KVM_ODD_BUFSIZ:-1001}
SRC=$REPO/tests/kernel-vm
export DEBIAN_FRONTEND=noninteractive LC_ALL=C

T0=$(date +%s)
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: setup: $*" >&2; exit 1; }
step() { echo "== $* ($(($(date +%s) - T0)) s)"; }

case $W in "$REPO" | "$REPO"/*) die "SCANSHADE_KVM_DIR must be outside the repository" ;; esac
mkdir -p "$W"

# ---- 1. host packages ------------------------------------------------------
need=()
for p in qemu-system-x86 busybox-static cpio gzip xz-utils gpiod libgpiod2 gcc make libc6-dev python3; do
  [[ $(dpkg-query -W -f='${Status}' "$p" 2>/dev/null) == *"ok installed"* ]] || need+=("$p")
done
if ((${#need[@]})); then
  step "apt-get install ${need[*]}"
  SUDO=; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq || die "apt-get update failed"
  $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null ||
    die "apt-get install ${need[*]} failed"
fi

# ---- 2. Debian's kernel: image, headers, the gpio-sim sources (cached) ----
KVER=$(apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/^ *Depends: linux-image-//p' | head -n1)
[ -n "$KVER" ] || die "cannot tell the kernel version (apt-cache depends linux-image-amd64)"
K=$W/kernel-$KVER
if [ ! -f "$K/.done" ]; then
  step "kernel $KVER: download and unpack"
  KABI=${KVER%-amd64}
  KSER=$(echo "$KVER" | cut -d. -f1,2)
  V=$(apt-cache show "linux-image-$KVER" | sed -n 's/^Version: //p' | head -n1)
  rm -rf "$K"; mkdir -p "$K/debs" "$K/img" "$K/hdr" "$K/src"
  fetch() { (cd "$K/debs" && apt-get download -qq "linux-image-$KVER=$V" "linux-headers-$KVER=$V" \
     "linux-headers-$KABI-common=$V" "linux-kbuild-$KSER=$V" "linux-source-$KSER=$V"); }
  fetch || { apt-get update -qq && fetch; } || die "apt-get download of the kernel packages failed"
  dpkg-deb --fsys-tarfile "$K"/debs/linux-image-"${KVER}"_*.deb | tar -x -C "$K/img" --wildcards \
    "./boot/vmlinuz-$KVER" "./boot/config-$KVER" '*/fs/configfs/configfs.ko'
  for p in "linux-headers-$KVER" "linux-headers-$KABI-common" "linux-kbuild-$KSER"; do
    dpkg -x "$K"/debs/"${p}"_*.deb "$K/hdr"
  done
  sed -i "s#^include /usr/src/#include $K/hdr/usr/src/#" "$K/hdr/usr/src/linux-headers-$KVER/Makefile"
  dpkg-deb --fsys-tarfile "$K"/debs/linux-source-"${KSER}"_*.deb |
    tar -xO "./usr/src/linux-source-$KSER.tar.xz" |
    tar -xJ -C "$K/src" --strip-components=1 --wildcards '*/drivers/gpio/gpio-sim.c' \
      '*/drivers/gpio/gpiolib*.h' '*/kernel/irq/irq_sim.c'
  rm -f "$K"/debs/linux-source-*.deb   # the biggest download; the three files are kept
  touch "$K/.done"
fi
KDIR=$K/hdr/usr/src/linux-headers-$KVER
CFG=$K/img/boot/config-$KVER
for opt in CONFIG_SPI_SPIDEV CONFIG_GPIO_CDEV CONFIG_DEBUG_FS CONFIG_SERIAL_8250_CONSOLE; do
  grep -q "^$opt=y" "$CFG" || die "kernel $KVER: $opt is not built in"
done

# ---- 3. modules: irq_sim + gpio-sim (Debian builds neither), spi-capture ---
M=$W/mod-$KVER
stamp=$(sha256sum <"$SRC/spi-capture.c" | cut -c1-16)
if [ ! -f "$M/.done-$stamp" ]; then
  step "modules: irq_sim gpio-sim spi-capture"
  rm -rf "$M"; mkdir -p "$M"
  cp "$K"/src/drivers/gpio/gpio-sim.c "$K"/src/drivers/gpio/gpiolib*.h "$K/src/kernel/irq/irq_sim.c" \
     "$SRC/spi-capture.c" "$M/"
  # irq_to_desc() is not exported to modules.
  sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq(irqnum);/' "$M/irq_sim.c"
  grep -q 'generic_handle_irq(irqnum);' "$M/irq_sim.c" || die "irq_sim.c: the patch did not apply"
  printf '\nMODULE_LICENSE("GPL");\n' >>"$M/irq_sim.c"
  echo 'obj-m := irq_sim.o gpio-sim.o spi-capture.o' >"$M/Kbuild"
  make -s -C "$KDIR" M="$M" -j2 modules >"$M/build.log" 2>&1 || { cat "$M/build.log"; die "module build failed"; }
  touch "$M/.done-$stamp"
fi

# ---- 4. the firmware and the host-side reference (--display sim) ----------
if [ ! -x "$FW" ]; then
  step "building scanshade-fw (release preset)"
  (cd "$REPO" && cmake --preset release >/dev/null && cmake --build build/release --target scanshade-fw -j2 >/dev/null) ||
    die "building scanshade-fw failed"
fi
[[ $(ldd "$FW") == *libgpiod.so.2* ]] || die "$FW is not linked against libgpiod 1.x (libgpiod.so.2)"
R=$W/run; rm -rf "$R"; mkdir -p "$R/host"
step "reference runs on --display sim"
SPHERE=$REPO/scenes/bench-sphere.toml
for s in pattern sphere; do
  scene=pattern; [ $s = sphere ] && scene=$SPHERE
  "$FW" --config "$SRC/scanshade-kvm.toml" --display sim --scene "$scene" --frames "$FRAMES" \
    --spi-log "$R/host/$s.log" --out-dir "$R/host/png-$s" --json >"$R/host/$s.json" ||
    die "scanshade-fw --display sim ($s) failed"
done

# ---- 5. the initramfs ------------------------------------------------------
step "initramfs"
F=$W/rootfs; rm -rf "$F"; mkdir -p "$F"/{bin,usr/bin,mods,proc,sys,dev,tmp,out,kvm/scenes}
cp /bin/busybox "$F/bin/"
add_bin() {  # a program and the shared libraries ldd finds for it
  cp "$1" "$F/usr/bin/"
  ldd "$1" | grep -o '/[^ ]*' | while read -r lib; do
    mkdir -p "$F$(dirname "$lib")"; cp -L "$lib" "$F$lib"
  done
}
add_bin "$FW"
for b in gpioset gpioget gpiodetect gpioinfo; do add_bin "/usr/bin/$b"; done
cp "$(find "$K/img" -name configfs.ko)" "$M"/irq_sim.ko "$M"/gpio-sim.ko "$M"/spi-capture.ko "$F/mods/"
cp "$SRC/scanshade-kvm.toml" "$F/kvm/"
cp "$SPHERE" "$F/kvm/scenes/"
cp "$SRC/init.sh" "$F/init"; chmod +x "$F/init"
(cd "$F" && find . | cpio -o -H newc --quiet | gzip -1) >"$W/initramfs.cpio.gz"

# ---- 6. boot ---------------------------------------------------------------
ACCEL=tcg; [ -w /dev/kvm ] && ACCEL=kvm
boot() {  # boot NAME SUITE [KERNEL ARGS...]: results in $R/NAME, the VM's files in $R/NAME/vm
  local d=$R/$1 suite=$2 size sum t
  shift 2
  mkdir -p "$d/vm"; : >"$d/out.tgz"
  step "booting $KVER under qemu ($ACCEL), suite $suite $*"
  t=$(date +%s)
  timeout "$TIMEOUT" qemu-system-x86_64 -machine pc -accel $ACCEL -cpu max -m 768 -smp 2 -display none \
    -no-reboot -monitor none -serial "file:$d/console.log" -serial "file:$d/out.tgz" \
    -kernel "$K/img/boot/vmlinuz-$KVER" -initrd "$W/initramfs.cpio.gz" \
    -append "console=ttyS0 panic=-1 loglevel=4 frames=$FRAMES suite=$suite $*" </dev/null || true
  VMSECS=$((VMSECS + $(date +%s) - t))
  grep -a '^KVM' "$d/console.log" | tr -d '\r' | sed 's/^KVM-//' | grep -v '^OUT' || true
  grep -aq '^KVM-DONE' "$d/console.log" ||
    { tail -n 40 "$d/console.log"; fail "$suite: the VM did not finish (console: $d/console.log)"; }
  fails=$((fails + $(grep -ac '^KVM-FAIL' "$d/console.log" || true)))
  read -r _ size sum < <(grep -a '^KVM-OUT ' "$d/console.log" | tail -n1 | tr -d '\r') || true
  if [ -n "${size:-}" ] && [ "$(head -c "$size" "$d/out.tgz" | sha256sum | cut -d' ' -f1)" = "$sum" ]; then
    head -c "$size" "$d/out.tgz" | tar -xz -C "$d/vm"
  else
    fail "$suite: copying the results out over the second serial port (size ${size:-?})"
  fi
}
T1=$(date +%s); VMSECS=0
boot main full
V=$R/main/vm
clock() {  # clock NAME DIR: commands at command_speed_hz, pixels at speed_hz
  if out=$(python3 "$SRC/check_capture.py" clocks "$2/cap-$1.log" "$2/hz-$1.bin" "$CMD_HZ" "$PX_HZ" 2>&1)
  then pass "$1: clocks: $out"; else fail "$1: clocks: $out"; fi
}
CMD_HZ=$(sed -n 's/^command_speed_hz *= *\([0-9]*\).*/\1/p' "$SRC/scanshade-kvm.toml")
PX_HZ=$(sed -n 's/^speed_hz *= *\([0-9]*\).*/\1/p' "$SRC/scanshade-kvm.toml")
for s in pattern sphere sigterm; do clock $s "$V"; done
vmpass=$(grep -ac '^KVM-PASS' "$R/main/console.log" || true)
[ "$vmpass" -ge 7 ] || fail "only $vmpass of 7 checks in the VM passed"

same() {  # same FILE_A FILE_B WHAT
  if [ -f "$1" ] && [ -f "$2" ] && cmp -s "$1" "$2"; then pass "$3 ($(stat -c %s "$1") bytes)"
  else fail "$3: $1 and $2 differ or are missing ($(cmp "$1" "$2" 2>&1 | head -n1))"; fi
}
for s in pattern sphere; do
  same "$V/cap-$s.log" "$R/host/$s.log" "$s: the kernel's capture equals --display sim's --spi-log"
  same "$V/cap-$s.log" "$V/fw-$s.log" "$s: the kernel's capture equals the firmware's own --spi-log"
done

# Line levels at each transfer (bit 0 D/C, 1 RESET, 2 backlight) and the ending.
for s in pattern sphere sigterm; do
  lev=$V/lev-$s.bin; cap=$V/cap-$s.log
  [ -s "$lev" ] && [ -s "$cap" ] || { fail "$s: no capture"; continue; }
  read -r n in_reset lit first last < <(od -An -v -tu1 "$lev" | tr -s ' ' '\n' | grep . |
    awk '{n++; if (int($1 / 2) % 2 == 0) r++; if (int($1 / 4) % 2) l++; if (n == 1) f = $1; z = $1}
         END {print n, r + 0, l + 0, f, z}')
  [ "$in_reset" = 0 ] && pass "$s: RESET released during all $n transfers" ||
    fail "$s: $in_reset of $n transfers happened with RESET asserted"
  if [ $((first & 4)) = 0 ] && [ "$lit" -gt 0 ] && [ $((last & 4)) = 0 ]; then
    pass "$s: backlight dark during init, lit for $lit transfers after the first frame, dark at the end"
  else fail "$s: backlight levels: first $first, lit $lit of $n, last $last"; fi
  tail=$(tail -c 12 "$cap" | od -An -v -tx1 | tr -d ' \n')
  [ "$tail" = 000100000028000100000010 ] && pass "$s: the stream ends DISPOFF, SLPIN (D/C low)" ||
    fail "$s: the stream does not end with DISPOFF, SLPIN: ...$tail"
done

# ---- 8. an odd spidev.bufsiz: the HAL must chunk to it (no EMSGSIZE), the
# picture must not change (same stream once adjacent same-D/C records merge).
if [ "$ODD" != 0 ]; then
  boot oddbuf bufsiz "spidev.bufsiz=$ODD"
  V=$R/oddbuf/vm
  for s in pattern sphere; do
    same "$V/cap-$s.log" "$V/fw-$s.log" "$s, bufsiz $ODD: the kernel's capture equals the firmware's own --spi-log"
    if out=$(python3 "$SRC/check_capture.py" merged "$V/cap-$s.log" "$R/host/$s.log" "$ODD" 2>&1)
    then pass "$s, bufsiz $ODD: every transfer fits, same stream as --display sim once merged: $out"
    else fail "$s, bufsiz $ODD: $out"; fi
    clock $s "$V"
  done
fi

echo "timings: prepare $((T1 - T0)) s, VM (boots, tests, poweroffs) $VMSECS s, total $(($(date +%s) - T0)) s, accel $ACCEL"
if [ "$fails" = 0 ]; then echo "kernel-vm-test: PASS"; exit 0; fi
echo "kernel-vm-test: FAIL ($fails), details in $R"
exit 1
