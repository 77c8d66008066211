#!/usr/bin/env python3
"""Write hand-made seed inputs for the fuzz targets.

Usage: gen_seeds.py OUTDIR    (creates OUTDIR/fuzz_frame and OUTDIR/fuzz_api)

The byte layout follows LLVMFuzzerTestOneInput in fuzz_frame.c: a byte
below 128 keeps the preset's value, so short inputs are mostly presets.
Seeds are named by what they exercise; run the fuzzer to grow the corpus.
"""
import hashlib
import os
import struct
import sys

KEEP = 0


def enum(v, count):     # fz_enum: a byte b in [128, 240) gives b % count
    return 128 + (v - 128) % count


def tab(i):             # fz_param: a value of the table
    return [128 + i]


def fixed16(x):         # fz_param: a u16 / 4096
    v = int(round(x * 4096))
    return [200, v & 255, v >> 8]


def chan_u8(v):         # fz_channel: v / 255
    return [0, v]


def chan_special(i):    # fz_channel: special[i] (0 NaN, 1 Inf, 2 -Inf, 3 denormal...)
    return [160 + (i - 160) % 17]


def frame(preset=0, primary=None, refine=None, escalate=None, mode=None, metric=None,
          isa=None, params=None, flags=None, transmit=0, alloc=None, w=8, h=8,
          window=None, size_byte=0, palette=((0, 0, 0, 0, 0), (255, 255, 255, 0, 0)),
          pattern=1, seed=1, stripe=20, abort=None, opad=0, cpad=0, runflags=0,
          prev=None, tiles_a=(), tiles_b=()):
    b = [preset]
    # metric: fuzz_frame still reads this byte but ignores it (the metric
    # option is gone; the byte keeps the stored corpus's layout)
    for v, count in ((primary, 2), (refine, 3), (escalate, 3), (mode, 3), (metric, 3), (isa, 4)):
        b.append(KEEP if v is None else enum(v, count))
    p = params or {}
    for name in ("scale", "floor", "cap", "fixed", "escalate_scale", "gamma", "jitter"):
        b += p.get(name, [KEEP])
    b.append(KEEP if flags is None else 128 + flags)  # 128 + f: f & 3
    b.append(transmit)
    if alloc is None:
        b.append(0)
    else:
        b += [200, alloc]
    b += [w - 1, h - 1]
    if window is None:
        b.append(0)
    else:
        b += [64] + list(window)
    b.append(size_byte)
    b.append(len(palette) - 1)
    for col in palette:
        for c in col:
            b += c if isinstance(c, list) else chan_u8(c)
    b.append(pattern)
    b += list(struct.pack("<I", seed))
    b.append(stripe)
    if abort is None:
        b.append(0)
    else:
        b += [240] + list(struct.pack("<H", abort))
    b += [opad, cpad, runflags]
    b += prev if prev else [KEEP]
    for t in (tiles_a, tiles_b):
        for split, cut in t:
            b += [split, cut]
        b += [0] * 20          # end of splits, then the order bytes
    return bytes(b)


def seeds_frame():
    s = {}
    grid = [(49, 3), (50, 4), (51, 1), (52, 2), (53, 5)]
    for preset in range(4):
        for mode in range(3):
            s[f"preset{preset}-mode{mode}"] = frame(preset, mode=mode, w=13, h=9,
                                                    params={"fixed": tab(25)}, tiles_a=grid, tiles_b=grid[:3])
    s["quad-nrooks-esc"] = frame(1, escalate=1, w=17, h=11, pattern=0, palette=((0, 0, 0, 0, 0), (255, 20, 0, 0, 0), (9, 200, 90, 0, 0)))
    s["tri-luma-transmit"] = frame(0, metric=2, transmit=1, w=10, h=10, pattern=2,
                                   palette=((10, 10, 10, 0, 0), (200, 100, 50, 0, 255)))
    s["max-metric-block-neigh"] = frame(2, metric=1, flags=3, w=21, h=7, pattern=0, tiles_a=grid, tiles_b=grid)
    s["window"] = frame(3, w=30, h=20, window=[5, 11, 3, 9], tiles_a=grid, tiles_b=grid[1:])
    s["window-oddedge"] = frame(0, mode=2, flags=1, w=31, h=21, window=[7, 12, 5, 6], tiles_b=grid)
    s["one-pixel"] = frame(0, w=1, h=1)
    s["one-row"] = frame(1, mode=1, w=64, h=1, tiles_b=grid)
    s["one-col"] = frame(2, mode=2, w=1, h=64, tiles_a=grid)
    s["big"] = frame(2, w=64, h=64, pattern=0, tiles_a=grid * 2, tiles_b=grid)
    s["specials-nan"] = frame(0, w=9, h=9, pattern=0, palette=((chan_special(0), 1, 1, 0, 0), (0, 0, 0, 0, 0)))
    s["specials-inf"] = frame(2, mode=2, w=9, h=9, pattern=0,
                              palette=((chan_special(1), chan_special(2), 1, 0, 0), (255, 255, 255, 0, 0)))
    s["specials-denormal"] = frame(1, w=9, h=9, pattern=0,
                                   palette=((chan_special(3), chan_special(4), chan_special(5), 0, 0),
                                            (chan_special(6), 3, 4, 0, 0)))
    s["specials-huge"] = frame(3, w=9, h=9, pattern=0,
                               palette=((chan_special(8), chan_special(9), 0, 0, 0), (chan_special(10), 0, 0, 0, 0)))
    s["all-nan"] = frame(0, mode=1, w=6, h=6, pattern=3, palette=((chan_special(0),) * 5,))
    s["all-nan-frame"] = frame(1, refine=0, escalate=0, w=6, h=6, pattern=3, palette=((chan_special(0),) * 5,))
    s["refine-none"] = frame(0, refine=0, escalate=0, w=12, h=12, pattern=0)
    s["gamma-limits"] = frame(0, params={"gamma": tab(6)}, w=8, h=8, pattern=0)
    s["gamma-10"] = frame(0, params={"gamma": tab(16)}, w=8, h=8, pattern=0)
    s["jitter-1"] = frame(2, params={"jitter": tab(9)}, w=12, h=12, pattern=0)
    s["floor-above-cap"] = frame(0, params={"floor": tab(12), "cap": tab(8)}, w=8, h=8)
    s["prev-mean"] = frame(0, mode=1, runflags=4, prev=fixed16(0.01), w=12, h=12, pattern=0)
    s["prev-mean-bad"] = frame(0, mode=1, runflags=4, prev=[250], w=12, h=12)
    s["fixed-zero"] = frame(2, mode=2, params={"fixed": tab(0)}, w=16, h=16, pattern=0)
    s["no-counts-no-stats"] = frame(0, runflags=3, w=11, h=5, pattern=0, tiles_b=grid)
    s["stride-pad"] = frame(1, opad=3, cpad=2, w=11, h=5, pattern=0, tiles_b=grid)
    s["abort-early"] = frame(0, abort=3, w=16, h=16, pattern=0)
    s["abort-render"] = frame(2, mode=2, params={"fixed": tab(0)}, abort=150, w=16, h=16, pattern=0)
    s["abort-render-frame"] = frame(0, params={"scale": tab(1)}, abort=140, w=16, h=16, pattern=0)
    s["alloc-fail-0"] = frame(0, alloc=0, w=8, h=8)
    s["alloc-fail-1"] = frame(0, alloc=1, w=8, h=8)
    s["alloc-fail-2"] = frame(2, mode=2, alloc=2, w=8, h=8, tiles_b=grid)
    for isa in range(4):
        s[f"isa{isa}"] = frame(2, isa=isa, metric=isa % 3, w=37, h=13, pattern=0, tiles_b=grid)
    # refused configurations
    s["bad-primary"] = frame(0, primary=2)
    s["bad-escalate-same"] = frame(0, escalate=1)
    s["bad-scale-nan"] = bytes([0, 0, 0, 0, 0, 0, 0, 250])
    s["bad-gamma"] = frame(0, params={"gamma": tab(5)})
    s["bad-jitter"] = frame(0, params={"jitter": tab(10)})
    s["bad-cap"] = frame(0, params={"cap": tab(14)})
    s["bad-flags"] = frame(0, flags=4)
    s["bad-allocator"] = bytes([0] * 16 + [254, 0])
    s["bad-window"] = frame(0, window=[250 - 64 + 64, 0, 0, 0, 0][:4]) if False else None
    s["bad-size"] = frame(0, size_byte=252)
    s["bad-preset"] = bytes([251])
    s["empty"] = b""
    # refine_budget is taken from the last byte (0xf0 + index)
    s["budget-quarter"] = frame(2, w=24, h=16, pattern=0, tiles_a=grid, tiles_b=grid) + bytes([0xf6])
    s["budget-tiny"] = frame(0, w=24, h=16, pattern=1, flags=2) + bytes([0xf1])
    s["budget-all"] = frame(1, w=12, h=12, pattern=0) + bytes([0xfa])
    s["bad-budget-nan"] = frame(0) + bytes([0xfe])
    s["bad-budget-above-1"] = frame(0) + bytes([0xfb])
    return {k: v for k, v in s.items() if v is not None}


def main():
    out = sys.argv[1]
    for target, seeds in (("fuzz_frame", seeds_frame()),):
        d = os.path.join(out, target)
        os.makedirs(d, exist_ok=True)
        for name, data in seeds.items():
            with open(os.path.join(d, "seed-" + name), "wb") as f:
                f.write(data)


if __name__ == "__main__":
    main()
