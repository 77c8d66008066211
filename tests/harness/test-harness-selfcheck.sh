#!/bin/sh
# Checks of the harness itself, so the floors measure what they claim:
# - flat scene: every anchor is exact (PSNR inf);
# - ramp scene (linear in x and y): the centre sample is the box mean, so
#   no-AA must agree with the 64x64 reference to within 8-bit rounding;
# - a constant dense field: every method exact, and the rounding counter
#   counts exactly the off-lattice samples (grid10 on an 8x field: the 8
#   grid points at 1/6 and 5/6 per pixel; noaa: none);
# - a zone plate: uniform supersampling must beat no-AA by a wide margin;
#   the missed share equals the bad share without refinement, and is
#   smaller with it.
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
. "${top_srcdir:-${srcdir:-.}}/tests/harness/harness-lib.sh"

fail=0

harness --scene flat --size 40x30 --cache "$HARNESS_CACHE" \
	--method noaa --method grid10 --method rooks8
for m in noaa grid10 rooks8; do
	expect "flat $m exact" 'v == "inf"' "$(kv_get flat $m psnr)"
done

harness --scene ramp --size 40x30 --cache "$HARNESS_CACHE" --method noaa
expect "ramp noaa PSNR >= 50" 'v == "inf" || v + 0 >= 50' "$(kv_get ramp noaa psnr)"
expect "ramp noaa max error <= 1/255" 'v + 0 <= 1.0001 / 255' "$(kv_get ramp noaa max)"

harness --scene zoneplate --size 40x30 --cache "$HARNESS_CACHE" --method noaa --method grid10
p0=$(kv_get zoneplate noaa psnr)
p1=$(kv_get zoneplate grid10 psnr)
expect "zoneplate grid10 beats noaa by >= 10 dB" "v + 0 >= $p0 + 10" "$p1"

# missed8 (bad pixels that kept their primary samples only): without
# refinement every pixel off by > 8/255 is missed; with it, fewer are
harness --scene zoneplate --size 40x30 --cache "$HARNESS_CACHE" --method paper-tri --refine none
s8=$(kv_get zoneplate 'paper-tri*' share8)
expect "zoneplate unrefined: missed8 = share8 ($s8) > 0" "v + 0 == $s8 && v + 0 > 0" \
	"$(kv_get zoneplate 'paper-tri*' missed8)"
harness --scene zoneplate --size 40x30 --cache "$HARNESS_CACHE" --method paper-tri
s8=$(kv_get zoneplate paper-tri share8)
expect "zoneplate paper-tri: missed8 < share8 ($s8)" "v + 0 < $s8" \
	"$(kv_get zoneplate paper-tri missed8)"
harness --scene zoneplate --size 40x30 --cache "$HARNESS_CACHE" --method grid10
expect "zoneplate grid10: no missed8 without sample counts" 'v + 0 == -1' \
	"$(kv_get zoneplate grid10 missed8)"

if command -v oiiotool >/dev/null 2>&1; then
	oiiotool --pattern constant:color=0.25,0.5,0.75 320x240 3 -d half \
		-o "$work/const.exr" || exit 99
	harness --field "$work/const.exr" --scale 8 --method noaa --method grid10 \
		--method rooks8 --method paper-tri
	for m in noaa grid10 rooks8 paper-tri; do
		expect "constant field $m exact" 'v == "inf"' "$(kv_get const $m psnr)"
	done
	expect "constant field noaa: 0 rounded" 'v == 0' "$(kv_get const noaa rounded)"
	expect "constant field grid10: 8 rounded per pixel" 'v == 8 * 40 * 30' \
		"$(kv_get const grid10 rounded)"
	expect "constant field paper-tri: no refinement" 'v + 0 == 0' \
		"$(kv_get const paper-tri refined)"
else
	echo "skip constant-field checks: oiiotool not installed"
fi
[ $kernel_failed -ne 0 ] && fail=1
exit $fail
