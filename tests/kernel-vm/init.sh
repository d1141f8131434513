#!/bin/busybox sh
# /init of the kernel-VM test's initramfs (scripts/kernel-vm-test.sh).
# Prints KVM-PASS:/KVM-FAIL: lines on the console, tars /out onto ttyS1 and
# announces it with "KVM-OUT <size> <sha256>", then "KVM-DONE" and powers off.
/bin/busybox --install -s /bin
export PATH=/bin:/usr/bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
mount -t debugfs none /sys/kernel/debug
ok() { echo "KVM-PASS: $*"; }
bad() { echo "KVM-FAIL: $*"; }
FRAMES=$(sed -n 's/.*frames=\([0-9]*\).*/\1/p' /proc/cmdline); FRAMES=${FRAMES:-3}
SUITE=$(sed -n 's/.*suite=\([a-z]*\).*/\1/p' /proc/cmdline)   # full, or bufsiz: the frame runs only
CFG=/kvm/scanshade-kvm.toml
CAP=/sys/kernel/debug/spi-capture

setup() {
  for m in configfs irq_sim gpio-sim; do insmod /mods/$m.ko || return 1; done
  mount -t configfs none /sys/kernel/config || return 1
  C=/sys/kernel/config/gpio-sim/scanshade
  mkdir $C $C/bank0 && echo 8 > $C/bank0/num_lines && echo scanshade-sim > $C/bank0/label || return 1
  for l in 0:dc 1:reset 2:backlight; do mkdir $C/bank0/line${l%%:*}; echo ${l#*:} > $C/bank0/line${l%%:*}/name; done
  echo 1 > $C/live || return 1
  CHIP=$(cat $C/bank0/chip_name)
  insmod /mods/spi-capture.ko gpio_label=scanshade-sim dc_line=0 reset_line=1 backlight_line=2 bus_num=2 || return 1
  i=0; while [ ! -e /dev/spidev2.0 ] && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
  [ -e /dev/spidev2.0 ]
}
if setup; then
  ok "kernel $(uname -r): gpio-sim $CHIP [scanshade-sim], /dev/spidev2.0 on spi-capture, spidev bufsiz $(cat /sys/module/spidev/parameters/bufsiz)"
else
  bad "setting up gpio-sim and spi-capture"; dmesg | tail -n 20
fi

ms() { cut -d' ' -f1 /proc/uptime | tr -d .; }   # centiseconds, good enough
save() { cat $CAP/log > /out/cap-$1.log; cat $CAP/levels > /out/lev-$1.bin; cat $CAP/clocks > /out/hz-$1.bin; cat $CAP/stats > /out/stats-$1.txt; }

# 1, 2: a few frames of the test pattern and of bench-sphere, through spidev + libgpiod.
for s in pattern sphere; do
  scene=pattern; [ $s = sphere ] && scene=/kvm/scenes/bench-sphere.toml
  echo > $CAP/clear
  t=$(ms)
  scanshade-fw --config $CFG --scene $scene --frames $FRAMES --spi-log /out/fw-$s.log --json \
    > /out/$s.json 2> /out/$s.err
  rc=$?; t=$(($(ms) - t))
  save $s
  if [ $rc = 0 ]; then ok "$s: $FRAMES frames on /dev/spidev2.0, exit 0 ($((t * 10)) ms in the VM; $(tr -d '\n' < /out/$s.json | cut -c1-90)...)"
  else bad "$s: exit $rc: $(cat /out/$s.err)"; fi
  grep -q 'overflow 0' /out/stats-$s.txt && grep -q 'gpio_errors 0' /out/stats-$s.txt ||
    bad "$s: capture trouble: $(tr '\n' ' ' < /out/stats-$s.txt)"
done

if [ "$SUITE" = full ]; then
# 3: no such spidev.
scanshade-fw --config $CFG --spi /dev/spidev7.0 --frames 1 > /dev/null 2> /out/missing.err; rc=$?
if [ $rc = 3 ] && grep -q '^error: .*/dev/spidev7.0.*dtparam=spi=on' /out/missing.err; then
  ok "missing /dev/spidev7.0: exit 3, $(cut -c1-70 /out/missing.err)..."
else bad "missing spidev: exit $rc (want 3 and a dtparam hint): $(cat /out/missing.err)"; fi

# 4: the RESET line held by another consumer (gpioset, libgpiod 1.6 tools).
gpioset --mode=signal $CHIP 1=1 & holder=$!
sleep 0.5
scanshade-fw --config $CFG --frames 1 > /dev/null 2> /out/busy.err; rc=$?
kill $holder; wait $holder 2>/dev/null
if [ $rc = 3 ] && grep -q '^error: GPIO line 1 (reset).*busy.*consumer "gpioset"' /out/busy.err; then
  ok "busy reset line: exit 3, $(cut -c1-90 /out/busy.err)..."
else bad "busy line: exit $rc (want 3 naming consumer gpioset): $(cat /out/busy.err)"; fi

# 5: SIGTERM while running (frames = 0): exit 0, dark, asleep.
echo > $CAP/clear
scanshade-fw --config $CFG --frames 0 --spi-log /out/fw-sigterm.log > /dev/null 2> /out/sigterm.err & fw=$!
i=0   # wait for at least two frames' worth of pixels (frame 0 is 115200 bytes)
while [ $(sed -n 's/^bytes //p' $CAP/stats) -lt 250000 ] && [ $i -lt 600 ] && kill -0 $fw 2>/dev/null; do
  sleep 0.1; i=$((i + 1))
done
kill -TERM $fw; wait $fw; rc=$?
save sigterm
if [ $rc = 0 ]; then ok "SIGTERM: exit 0 after $(sed -n 's/^transfers //p' $CAP/stats) transfers"
else bad "SIGTERM: exit $rc: $(cat /out/sigterm.err)"; fi
bl=$(cat /sys/devices/platform/$(cat $C/dev_name)/$CHIP/sim_gpio2/value)
[ "$bl" = 0 ] && ok "SIGTERM: backlight line low after exit (gpio-sim value $bl; released lines fall to their pull, the host checks the level at SLPIN)" ||
  bad "SIGTERM: backlight line is $bl after exit"

fi

# Results out over the second serial port, raw.
dmesg > /out/dmesg.txt
tar -c -C /out . | gzip -1 > /tmp/out.tgz
stty -F /dev/ttyS1 raw -echo 115200
cat /tmp/out.tgz > /dev/ttyS1
echo "KVM-OUT $(wc -c < /tmp/out.tgz) $(sha256sum /tmp/out.tgz | cut -d' ' -f1)"
sleep 1
echo "KVM-DONE uptime $(cut -d' ' -f1 /proc/uptime) s"
poweroff -f
