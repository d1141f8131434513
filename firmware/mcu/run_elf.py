#!/usr/bin/python3
"""Runs a scanshade bare-metal ELF (firmware/mcu/target) in Unicorn as the
Cortex-M it was built for, captures the bands it hands to flush(y0, lines,
pixels) for each frame it renders, and compares them bit for bit with the
host's render of the same scene (scanshade-sim render --frame N --out PNG).

Also counts, per frame (between the frame_begin and frame_end markers), the
instructions executed and the calls of the compiler's arithmetic helpers
(__aeabi_lmul: 64-bit multiply; __aeabi_uldivmod / __aeabi_ldivmod: 64-bit
divide; __aeabi_uidiv / __aeabi_idiv: 32-bit divide where the CPU has none),
and the deepest stack (the stack region is painted before the run).

--profile N adds the N functions that execute the most instructions (each
executed block charged to the function symbol it lies in: inlined code counts
for its caller); --calls N the N busiest call sites (callee, the caller's
function and source line by addr2line, calls); --lines N the N source lines
(the innermost inlined location of each executed instruction, by addr2line)
that execute the most instructions; --inclusive REGEX, per function whose
demangled name matches, the instructions executed from its entry until it
returns to its caller, callees included (the outermost call where calls
nest). All four over the whole run (start-up and every frame).

Prints one JSON object; exit status 0 when every frame matches, 1 when one
does not (or the run faults), 2 on bad arguments.

Usage: run_elf.py ELF --scene SCENE.toml --sim SCANSHADE_SIM --cpu cortex-m0plus|cortex-m4
"""
import argparse
import atexit
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

from unicorn import Uc, UcError, UC_ARCH_ARM, UC_MODE_THUMB, UC_MODE_MCLASS, UC_HOOK_BLOCK, UC_HOOK_CODE
from unicorn import arm_const as A

FLASH = (0x00000000, 2 << 20)
RAM = (0x20000000, 8 << 20)
PAINT = 0xA5
# (libgcc's aliases, __muldi3 and the like, share these addresses: hooked once, by these names)
HELPERS = ["__aeabi_lmul", "__aeabi_uldivmod", "__aeabi_ldivmod", "__aeabi_uidiv", "__aeabi_idiv",
           "__aeabi_uidivmod", "__aeabi_idivmod"]


def fail(msg, status=2):
    print(f"error: {msg}", file=sys.stderr)
    sys.exit(status)


def read_elf(path):
    """PT_LOAD segments (load address, bytes) of a 32-bit little-endian ELF."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"\x7fELF" or data[4] != 1 or data[5] != 1:
        fail(f"{path}: not a 32-bit little-endian ELF")
    e_phoff, = struct.unpack_from("<I", data, 28)
    e_phentsize, e_phnum = struct.unpack_from("<HH", data, 42)
    segments = []
    for i in range(e_phnum):
        p_type, p_offset, _vaddr, p_paddr, p_filesz, _memsz, _flags, _align = struct.unpack_from(
            "<8I", data, e_phoff + i * e_phentsize)
        if p_type == 1 and p_filesz > 0:
            segments.append((p_paddr, data[p_offset:p_offset + p_filesz]))
    return segments


def symbols(nm, path):
    out = subprocess.run([nm, path], check=True, capture_output=True, text=True).stdout
    syms = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3:
            syms[parts[2]] = int(parts[0], 16)
    return syms


def read_png_rgb8(path):
    """8-bit RGB, non-interlaced PNG (what scanshade-sim writes) -> (w, h, bytes)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path}: not a PNG", 1)
    pos, idat, w, h = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack_from(">I4s", data, pos)
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            w, h, depth, colour, _c, _f, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour != 2 or interlace != 0:
                fail(f"{path}: not 8-bit RGB non-interlaced", 1)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride, bpp = 3 * w, 3
    out = bytearray(stride * h)
    prev = bytearray(stride)
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ft == 1:
                line[i] = (line[i] + a) & 255
            elif ft == 2:
                line[i] = (line[i] + b) & 255
            elif ft == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return w, h, bytes(out)


def expand565(v):
    r, g, b = v >> 11, (v >> 5) & 63, v & 31
    return ((r << 3) | (r >> 2), (g << 2) | (g >> 4), (b << 3) | (b >> 2))


def thumb_count(mem, address, size):
    """Instructions in a block of Thumb code: 32-bit ones start with 0b11101/0b11110/0b11111.

    Counted per translated block (one hook call per block, not per
    instruction: a per-instruction hook makes a Phong frame take minutes).
    The same as a per-instruction hook counts on the Cortex-M0+; on the M4
    it also counts the IT instructions, which the per-instruction hook skips
    (checked on the bench sphere: 2 % more on the M4)."""
    n, off = 0, 0
    while off < size:
        hw = mem[off] | (mem[off + 1] << 8)
        off += 4 if (hw >> 11) >= 0b11101 else 2
        n += 1
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("elf")
    ap.add_argument("--scene", required=True, help="the scene the ELF was baked from")
    ap.add_argument("--sim", required=True, help="scanshade-sim, for the host render")
    ap.add_argument("--cpu", required=True, choices=["cortex-m0plus", "cortex-m4"])
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--no-compare", action="store_true", help="count only")
    ap.add_argument("--profile", type=int, default=0, metavar="N",
                    help="also list the N functions that execute the most instructions (over the whole run)")
    ap.add_argument("--calls", type=int, default=0, metavar="N",
                    help="also list the N call sites that make the most calls, with their source lines")
    ap.add_argument("--lines", type=int, default=0, metavar="N",
                    help="also list the N source lines that execute the most instructions")
    ap.add_argument("--inclusive", metavar="REGEX",
                    help="also count, per function whose demangled name matches, the instructions from its entry to its return")
    ap.add_argument("--addr2line", default="arm-none-eabi-addr2line")
    ap.add_argument("--keep", help="directory to keep the host PNGs and the emulator's frames (PPM) in")
    args = ap.parse_args()
    if not os.path.isfile(args.elf):
        fail(f"{args.elf}: no such file")

    syms = symbols(args.nm, args.elf)
    for s in ("flush", "frame_begin", "frame_end", "scanshade_halt", "__stack_bottom", "__stack_top"):
        if s not in syms:
            fail(f"{args.elf}: no symbol {s}")

    uc = Uc(UC_ARCH_ARM, UC_MODE_THUMB | UC_MODE_MCLASS)
    uc.ctl_set_cpu_model(A.UC_CPU_ARM_CORTEX_M0 if args.cpu == "cortex-m0plus" else A.UC_CPU_ARM_CORTEX_M4)
    uc.mem_map(*FLASH)
    uc.mem_map(*RAM)
    for addr, blob in read_elf(args.elf):
        uc.mem_write(addr, blob)
    stack_lo, stack_hi = syms["__stack_bottom"], syms["__stack_top"]
    uc.mem_write(stack_lo, bytes([PAINT]) * (stack_hi - stack_lo))

    state = {"count": 0, "frame": None, "start": 0, "helpers": {}, "width": None}
    frames = []
    bands = {}  # frame -> list of (y0, lines, bytes)
    cache = {}

    per_block = {}

    per_block_size = {}  # (address, size) -> times executed, for --lines
    entries = set(a & ~1 for n, a in syms.items() if args.calls)  # function starts, for --calls
    call_sites = {}  # (callee start, return address) -> calls
    watched = {}  # --inclusive: function start -> name
    if args.inclusive:
        try:
            pattern = re.compile(args.inclusive)
        except re.error as e:
            fail(f"--inclusive {args.inclusive}: {e}")
        for a, name in text_symbols(args.nm, args.elf).items():
            if pattern.search(name):
                watched[a] = name
        if not watched:
            fail(f"{args.elf}: no function matches --inclusive {args.inclusive}")
    inside = []  # the watched calls under way: [name, return address, stack pointer at entry, instructions]
    inclusive = {}  # name -> [calls, instructions]

    def on_block(u, address, size, _):
        k = (address, size)
        n = cache.get(k)
        if n is None:
            n = thumb_count(u.mem_read(address, size), address, size)
            cache[k] = n
        state["count"] += n
        if watched:
            if inside and address == inside[-1][1] and u.reg_read(A.UC_ARM_REG_SP) >= inside[-1][2]:
                name, _r, _s, m = inside.pop()  # returned to the caller
                e = inclusive.setdefault(name, [0, 0])
                e[0] += 1
                e[1] += m
            if address in watched and not any(c[0] == watched[address] for c in inside):
                inside.append([watched[address], u.reg_read(A.UC_ARM_REG_LR) & ~1, u.reg_read(A.UC_ARM_REG_SP), 0])
            for c in inside:
                c[3] += n
        if args.profile:
            per_block[address] = per_block.get(address, 0) + n
        if args.lines:
            per_block_size[k] = per_block_size.get(k, 0) + 1
        if args.calls and address in entries:
            # a block that starts at a function symbol: a call (or a tail
            # call, then the return address is the first caller's)
            c = (address, u.reg_read(A.UC_ARM_REG_LR) & ~1)
            call_sites[c] = call_sites.get(c, 0) + 1

    def on_flush(u, *_):
        y0, lines, ptr = (u.reg_read(r) for r in (A.UC_ARM_REG_R0, A.UC_ARM_REG_R1, A.UC_ARM_REG_R2))
        bands.setdefault(state["frame"], []).append((y0, lines, ptr))
        # the pixels are read now: the band buffer is reused for the next band
        bands[state["frame"]][-1] = (y0, lines, bytes(u.mem_read(ptr, lines * state["width"] * 2)))

    def on_begin(u, *_):
        state["frame"] = u.reg_read(A.UC_ARM_REG_R0)
        state["start"] = state["count"]
        state["helpers"] = {}

    def on_end(u, *_):
        frames.append({"frame": u.reg_read(A.UC_ARM_REG_R0),
                       "instructions": state["count"] - state["start"],
                       "dropped": u.reg_read(A.UC_ARM_REG_R1),
                       "pixels_shaded": u.reg_read(A.UC_ARM_REG_R2),
                       "helper_calls": dict(sorted(state["helpers"].items()))})

    def helper_hook(name):
        def hook(u, *_):
            state["helpers"][name] = state["helpers"].get(name, 0) + 1
        return hook

    work = tempfile.mkdtemp(prefix="scanshade-mcu-") if not args.keep else args.keep
    os.makedirs(work, exist_ok=True)
    if not args.keep:  # the host renders go with the run (fail's sys.exit included)
        atexit.register(shutil.rmtree, work, ignore_errors=True)

    # The host render of each frame the ELF draws (frame 0 and the later one
    # named by its SCANSHADE_MCU_LATER_FRAME): found by running, so the frame
    # list comes from the ELF itself; the width first from frame 0's PNG.
    def host_png(frame):
        path = os.path.join(work, f"host-{frame:04d}.png")
        if not os.path.exists(path):
            r = subprocess.run([args.sim, "render", args.scene, "--frame", str(frame), "--out", path],
                               capture_output=True, text=True)
            if r.returncode != 0:
                fail(f"host render failed: {r.stderr.strip()}", 1)
        return read_png_rgb8(path)

    w, h, _ = host_png(0)
    state["width"] = w

    uc.hook_add(UC_HOOK_BLOCK, on_block)
    uc.hook_add(UC_HOOK_CODE, on_flush, begin=syms["flush"] & ~1, end=syms["flush"] & ~1)
    uc.hook_add(UC_HOOK_CODE, on_begin, begin=syms["frame_begin"] & ~1, end=syms["frame_begin"] & ~1)
    uc.hook_add(UC_HOOK_CODE, on_end, begin=syms["frame_end"] & ~1, end=syms["frame_end"] & ~1)
    hooked = set()
    for name in HELPERS:
        if name in syms and syms[name] & ~1 not in hooked:
            a = syms[name] & ~1
            hooked.add(a)
            uc.hook_add(UC_HOOK_CODE, helper_hook(name), begin=a, end=a)

    sp, = struct.unpack("<I", uc.mem_read(0, 4))
    reset, = struct.unpack("<I", uc.mem_read(4, 4))
    uc.reg_write(A.UC_ARM_REG_SP, sp)
    result = {"elf": os.path.basename(args.elf), "cpu": args.cpu, "scene": args.scene, "width": w, "height": h}
    try:
        uc.emu_start(reset | 1, syms["scanshade_halt"] & ~1, count=2_000_000_000)
    except UcError as e:
        pc = uc.reg_read(A.UC_ARM_REG_PC)
        result["fault"] = f"{e} at pc 0x{pc:08x}"
    if uc.reg_read(A.UC_ARM_REG_PC) & ~1 != syms["scanshade_halt"] & ~1 and "fault" not in result:
        result["fault"] = f"stopped at pc 0x{uc.reg_read(A.UC_ARM_REG_PC):08x}, not at scanshade_halt"

    painted = bytes(uc.mem_read(stack_lo, stack_hi - stack_lo))
    used = next((i for i, b in enumerate(painted) if b != PAINT), len(painted))
    result["stack_bytes"] = len(painted) - used
    result["stack_reserved"] = len(painted)

    ok = "fault" not in result and len(frames) > 0
    for fr in frames:
        got = sorted(bands.get(fr["frame"], []))
        rows = sum(lines for _, lines, _ in got)
        fr["rows_flushed"] = rows
        if args.no_compare:
            continue
        _, _, ref = host_png(fr["frame"])
        emu = bytearray(w * h * 3)
        for y0, lines, pix in got:
            for i in range(lines * w):
                v = pix[2 * i] | (pix[2 * i + 1] << 8)
                emu[(y0 * w + i) * 3:(y0 * w + i) * 3 + 3] = bytes(expand565(v))
        diff = sum(1 for i in range(w * h) if emu[3 * i:3 * i + 3] != ref[3 * i:3 * i + 3])
        fr["pixels_differing"] = diff
        fr["match"] = rows == h and diff == 0 and fr["dropped"] == 0
        ok = ok and fr["match"]
        if args.keep:
            with open(os.path.join(work, f"emu-{fr['frame']:04d}.ppm"), "wb") as f:
                f.write(b"P6 %d %d 255\n" % (w, h) + bytes(emu))
    result["frames"] = frames
    result["match"] = ok
    if watched:
        result["inclusive"] = [{"function": f, "calls": c, "instructions": n}
                               for f, (c, n) in sorted(inclusive.items(), key=lambda kv: -kv[1][1])]
    if args.profile or args.calls:
        # functions by address (text symbols, demangled), each block charged to the one it lies in
        starts = sorted(text_symbols(args.nm, args.elf).items())
        import bisect
        keys = [a for a, _ in starts]
        per_function = {}
        for address, n in per_block.items():
            i = bisect.bisect_right(keys, address) - 1
            name = starts[i][1] if i >= 0 else "?"
            per_function[name] = per_function.get(name, 0) + n
        total = sum(per_function.values())

        def function_at(address):
            i = bisect.bisect_right(keys, address) - 1
            return starts[i][1] if i >= 0 else "?"
    if args.profile:
        result["profile"] = [{"function": f, "instructions": n, "share": round(n / total, 4)}
                             for f, n in sorted(per_function.items(), key=lambda kv: -kv[1])[:args.profile]]
    if args.calls:
        # the call instruction is the one before the return address (BL: 4 bytes, BLX reg: 2);
        # the calls of one callee from one source line are summed (a line may call it more than once)
        where = source_lines(args.addr2line, args.elf, [ret - 2 for (_c, ret) in call_sites])
        per_site = {}
        for (callee, ret), n in call_sites.items():
            k = (function_at(callee), function_at(ret), where.get(ret - 2, "?"))
            per_site[k] = per_site.get(k, 0) + n
        result["calls"] = [{"callee": callee, "caller": caller, "site": site, "calls": n}
                           for (callee, caller, site), n in sorted(per_site.items(), key=lambda kv: -kv[1])[:args.calls]]
    if args.lines:
        per_insn = {}
        for (address, size), times in per_block_size.items():
            mem = uc.mem_read(address, size)
            off = 0
            while off < size:
                hw = mem[off] | (mem[off + 1] << 8)
                per_insn[address + off] = per_insn.get(address + off, 0) + times
                off += 4 if (hw >> 11) >= 0b11101 else 2
        where = source_lines(args.addr2line, args.elf, list(per_insn))
        per_line = {}
        for a, n in per_insn.items():
            per_line[where.get(a, "?")] = per_line.get(where.get(a, "?"), 0) + n
        total = sum(per_line.values())
        result["lines"] = [{"line": l, "instructions": n, "share": round(n / total, 4)}
                           for l, n in sorted(per_line.items(), key=lambda kv: -kv[1])[:args.lines]]
    print(json.dumps(result))
    return 0 if ok else 1


def text_symbols(nm, elf):
    """Function start -> demangled name; of aliases (__muldi3 = __aeabi_lmul) the __aeabi_ one."""
    text = subprocess.run([nm, "-C", "-n", "--defined-only", elf], check=True, capture_output=True, text=True).stdout
    names = {}
    for line in text.splitlines():
        p = line.split(" ", 2)
        if len(p) == 3 and p[1] in "TtWw":
            a = int(p[0], 16) & ~1
            if a not in names or p[2].startswith("__aeabi_"):
                names[a] = re.sub(r" \[clone [^]]*\]$", "", p[2])
    return names


def source_lines(addr2line, elf, addresses):
    """address -> 'file:line' of the innermost inlined location (the ELF's debug line table)."""
    if not addresses:
        return {}
    out = subprocess.run([addr2line, "-e", elf], input="\n".join(f"{a:x}" for a in addresses),
                         check=True, capture_output=True, text=True).stdout.splitlines()
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))) + os.sep

    def short(line):
        line = line.split(" (discriminator")[0]
        path, _, num = line.rpartition(":")
        path = os.path.normpath(path)
        path = path[len(root):] if path.startswith(root) else path
        i = path.find("core/include/")
        if i >= 0:
            path = path[i:]
        elif os.path.isabs(path) or path.startswith(".."):
            path = "/".join(path.split("/")[-2:])  # libgcc, newlib: their own build trees
        return f"{path}:{num}"
    return {a: short(l) for a, l in zip(addresses, out)}


if __name__ == "__main__":
    sys.exit(main())
