#!/bin/sh
# The kernel's image and sample counts must not depend on tiling or thread
# count (flipaa.h, "Two ways to render a frame"), in FRAME mode and in the
# one-pass modes, and its statistics must agree with what the trace
# callback saw.  flipaa-render --check-tiling renders every kernel row a
# second time with 7x7 tiles on 2 threads and compares bit for bit; the
# bookkeeping checks run on every kernel row (exit status 3 on a mismatch).
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
. "${top_srcdir:-${srcdir:-.}}/tests/harness/harness-lib.sh"

for scene in checker highlights; do
	harness --scene "$scene" --size 61x43 --cache "$HARNESS_CACHE" --tile 16 \
		--check-tiling --method paper-tri --method paper-quad --method fast --method high \
		--method tree
	for mode in previous fixed; do
		harness --scene "$scene" --size 61x43 --cache "$HARNESS_CACHE" --tile 16 \
			--check-tiling --mode "$mode" --method paper-tri --method paper-quad --method tree
	done
done
harness --field "$FIELDS/shadows-80x60-s8.exr" --scale 8 --tile 32 --check-tiling \
	--method paper-tri --method fast --method tree
# every kernel row must have produced a result line
rows=$(grep -c . "$work/rows")
if [ "$rows" -ne 25 ]; then
	echo "ERROR: expected 25 result rows, got $rows"
	exit 99
fi
if [ $kernel_failed -ne 0 ]; then
	exit 1
fi
echo "ok: $rows kernel rows tiling-independent, bookkeeping consistent"
exit 0
