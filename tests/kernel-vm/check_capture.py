#!/usr/bin/env python3
"""Checks on spi-capture's output for scripts/kernel-vm-test.sh.

  check_capture.py clocks CAPTURE.log CLOCKS.bin COMMAND_HZ PIXEL_HZ
      every command byte and its parameters went at COMMAND_HZ, every
      RAMWR pixel payload at PIXEL_HZ (the clock each transfer asked for)
  check_capture.py merged CAPTURE.log REFERENCE.log BUFSIZ
      no transfer is longer than BUFSIZ, and the two --spi-log streams are
      the same once consecutive records with the same D/C level are merged
Prints one line; exit status 1 when the check fails.
"""
import sys

RAMWR = 0x2C


def records(path):
    b = open(path, 'rb').read()
    i, out = 0, []
    while i < len(b):
        if len(b) - i < 5 or b[i] > 1:
            sys.exit(f"{path}: not a --spi-log stream at byte {i}")
        n = int.from_bytes(b[i + 1:i + 5], 'little')
        out.append((b[i], b[i + 5:i + 5 + n]))
        i += 5 + n
    return out


def merged(recs):
    out = []
    for dc, data in recs:
        if out and out[-1][0] == dc:
            out[-1][1].extend(data)
        else:
            out.append([dc, bytearray(data)])
    return out


def clocks(cap, hz_path, cmd_hz, px_hz):
    recs = records(cap)
    raw = open(hz_path, 'rb').read()
    hz = [int.from_bytes(raw[i:i + 4], 'little') for i in range(0, len(raw), 4)]
    if len(hz) != len(recs):
        sys.exit(f"{len(recs)} transfers but {len(hz)} clocks")
    last_cmd, n_cmd, n_px = None, 0, 0
    for k, ((dc, data), f) in enumerate(zip(recs, hz)):
        if dc == 0:
            last_cmd = data[-1] if data else None
        want = px_hz if dc == 1 and last_cmd == RAMWR else cmd_hz
        if f != want:
            what = 'pixels' if want == px_hz else 'command' if dc == 0 else f'parameters of 0x{last_cmd:02x}'
            sys.exit(f"transfer {k} ({what}) at {f} Hz, want {want} Hz")
        n_px += want == px_hz
        n_cmd += want != px_hz
    print(f"{n_cmd} command/parameter transfers at {cmd_hz} Hz, {n_px} pixel transfers at {px_hz} Hz")


def merge_check(cap, ref, limit):
    c, r = records(cap), records(ref)
    longest = max(len(d) for _, d in c)
    if longest > limit:
        sys.exit(f"a transfer of {longest} bytes, over bufsiz {limit}")
    if merged(c) != merged(r):
        sys.exit("the merged streams differ")
    print(f"{len(c)} transfers (sim: {len(r)}), longest {longest}")


if __name__ == '__main__':
    if len(sys.argv) == 6 and sys.argv[1] == 'clocks':
        clocks(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]))
    elif len(sys.argv) == 5 and sys.argv[1] == 'merged':
        merge_check(sys.argv[2], sys.argv[3], int(sys.argv[4]))
    else:
        sys.exit(__doc__)
