#!/usr/bin/python3
"""Checks a scanshade bare-metal ELF's symbols (arm-none-eabi-nm):

- no floating-point code: no soft-float helper (__aeabi_f*/__aeabi_d*,
  __addsf3 and the like, conversions) and no libm function;
- no heap: no malloc/free/realloc/calloc, _sbrk, operator new/delete;
- a flat-only scene's ELF (its file name contains "flat") carries no code that
  interpolates colours or normals: none of the Gouraud kernel
  (draw_triangle_565<F, true>, gouraud_span_565) and no raster instance with
  more than the depth attribute (draw_triangle/draw_convex/chain_to/inner_steps
  with K > 1); the other ELFs must have such code, so a renamed function makes
  this check fail rather than pass for nothing;
- fast Phong's code (setup_phong_fast, phong_fast_span, fast_node_at,
  fast_pixels) in the ELF of a scene that sets a Phong tolerance (its file
  name contains "phong-fast") and in no other (the bake leaves
  features.fast_phong off there, so none of it may be compiled in);
- no signed division routine (__aeabi_idiv, __aeabi_idivmod, __divsi3,
  __aeabi_ldivmod, __divdi3): the core divides unsigned only (div_floor in
  core/fixed.hpp), so that only the unsigned routines are linked (the signed
  ones are another 1 KiB of a Cortex-M0+'s code);
- a Cortex-M0+ ELF (its file name contains "m0plus") has no 64-bit division
  routine (__aeabi_uldivmod, __udivmoddi4): the core's 64-bit divisions are
  div_u64_by / mod_u64_by and reciprocal_62 (core/wide.hpp), in 32-bit words
  there (libgcc's routine is 470 bytes of its code and about 580
  instructions a call; a Cortex-M4 divides with it faster).

Prints what it found; exit status 0 when every check holds, 1 when one does not.
"""
import argparse
import re
import subprocess
import sys

FLOAT = re.compile(r"^(__aeabi_(f|d|[iul]+2[fd]|[fd]2)|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sdt]f[23]$|"
                   r"__(fix|fixuns|float|floatun)[a-z]*[sdt]f|__extendsfdf2|__truncdfsf2|"
                   r"(sqrt|sin|cos|tan|pow|exp|log|floor|ceil|fabs|fmod)f?$)")
HEAP = re.compile(r"^(_?malloc|_?free|_?calloc|_?realloc|_malloc_r|_free_r|_sbrk|sbrk|_sbrk_r|__malloc_.*|"
                  r"_Znw[jm].*|_Zna[jm].*|_Zdl.*|_Zda.*|__cxa_allocate_exception)$")
INTERPOLATING = re.compile(r"draw_triangle_565<[^>]*, true>|gouraud_span_565|"
                           r"(draw_triangle|draw_convex|inner_steps)<[^>]*, ([2-9]|\d\d)[,>]|chain_to<([2-9]|\d\d)>")
# a function of fast Phong's own (its name, not a parameter type: draw_triangle takes a fast_phong_terms pointer in every build)
SIGNED_DIVISION = re.compile(r"^(__aeabi_idiv|__aeabi_idivmod|__divsi3|__aeabi_ldivmod|__divdi3|__gnu_ldivmod_helper)$")
WIDE_DIVISION = re.compile(r"^(__aeabi_uldivmod|__udivmoddi4|__udivdi3|__umoddi3)$")
FAST_PHONG = re.compile(r"(^|[ :])(setup_phong_fast|phong_fast_span|phong_fast_span_of|fast_node_at|fast_pixels)<")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("elf")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    args = ap.parse_args()
    raw = subprocess.run([args.nm, args.elf], check=True, capture_output=True, text=True).stdout
    names = [line.split()[-1] for line in raw.splitlines() if len(line.split()) >= 2]
    code = subprocess.run([args.nm, "-C", "--defined-only", args.elf], check=True, capture_output=True, text=True).stdout
    # the demangled names of functions (text symbols), with the feature set shortened
    functions = [re.sub(r"features\{[^}]*\}", "F", line.split(" ", 2)[2])
                 for line in code.splitlines() if len(line.split(" ", 2)) == 3 and line.split(" ", 2)[1] in "TtWw"]
    ok = True
    floats = sorted({n for n in names if FLOAT.search(n)})
    heap = sorted({n for n in names if HEAP.search(n)})
    if floats:
        print("floating-point symbols: " + ", ".join(floats))
        ok = False
    if heap:
        print("heap symbols: " + ", ".join(heap))
        ok = False
    signed_division = sorted({n for n in names if SIGNED_DIVISION.search(n)})
    if signed_division:
        print("signed division routines (the core divides unsigned: core/fixed.hpp div_floor): " + ", ".join(signed_division))
        ok = False
    m0plus = "m0plus" in args.elf.rsplit("/", 1)[-1]
    wide_division = sorted({n for n in names if m0plus and WIDE_DIVISION.search(n)})
    if wide_division:
        print("64-bit division routines (the core divides 64-bit values in words: core/wide.hpp div_u64_by): " +
              ", ".join(wide_division))
        ok = False
    interpolating = sorted({m.group(0) for f in functions for m in [INTERPOLATING.search(f)] if m})
    flat_only = "flat" in args.elf.rsplit("/", 1)[-1]
    if flat_only and interpolating:
        print("flat-only ELF with colour/normal interpolation code: " + ", ".join(interpolating))
        ok = False
    if not flat_only and not interpolating:
        print("no colour/normal interpolation code found in a Gouraud/Phong ELF: the names this check looks for changed")
        ok = False
    fast = sorted({m.group(2) for f in functions for m in [FAST_PHONG.search(f)] if m})
    fast_scene = "phong-fast" in args.elf.rsplit("/", 1)[-1]
    if fast_scene and not {"setup_phong_fast", "fast_node_at"} <= set(fast):
        print("fast Phong ELF without fast Phong's set-up and node functions (found: " + (", ".join(fast) or "none") +
              "): the feature is off or the names this check looks for changed")
        ok = False
    if not fast_scene and fast:
        print("ELF of a scene without a Phong tolerance with fast Phong code: " + ", ".join(fast))
        ok = False
    print(f"{args.elf}: {len(names)} symbols; float: {len(floats)}, heap: {len(heap)}, signed division: {len(signed_division)}, "
          f"64-bit division: {len(wide_division)}, "
          f"interpolation instances: {len(interpolating)} ({'flat-only' if flat_only else 'shaded'}), "
          f"fast Phong functions: {len(fast)} ({'expected' if fast_scene else 'none expected'}): {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
