#!/bin/sh
# stages-ir.sh - the kernel's instructions per pixel by API call, a count
# that does not move between runs (make bench times the same calls).
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
#
#   stages-ir.sh [--bench PATH] [--size N] [--preset NAME]
#
# Runs `flipaa-bench --count flat` and `--count checker` (one FRAME-mode
# frame of N x N, default 512, 64-pixel tiles, the default ISA) under
# valgrind --tool=callgrind and prints, per callback, the instructions
# (callgrind's Ir, inclusive: the library's calls into libc and libm
# counted, the trace callback's own instructions too, which are a few per
# ray) of flipaa_frame_create, flipaa_presample, flipaa_frame_finish_presample
# and flipaa_render_tile over all tiles, per pixel.  frame_create is the
# fixed price of a frame (the encoding table) spread over its pixels.
# A benchmark, not a test: exits 0 with a note when valgrind is missing.
set -u

bench=tests/bench/flipaa-bench
size=512
preset=fast
while [ $# -gt 0 ]; do
	case "$1" in
	--bench) bench=$2; shift 2 ;;
	--size) size=$2; shift 2 ;;
	--preset) preset=$2; shift 2 ;;
	*) echo "usage: $0 [--bench PATH] [--size N] [--preset NAME]" >&2; exit 2 ;;
	esac
done
case "$size" in
'' | *[!0-9]* | 0*) echo "stages-ir: size '$size' is not a number of pixels (for example 512)" >&2; exit 2 ;;
esac
if [ "$size" -gt 16384 ]; then
	echo "stages-ir: size $size is above 16384 (valgrind would take hours)" >&2
	exit 2
fi
for t in valgrind callgrind_annotate; do
	command -v "$t" >/dev/null 2>&1 || { echo "stages-ir: $t not found; not measured"; exit 0; }
done
if [ ! -x "$bench" ]; then
	echo "stages-ir: no $bench (make tests/bench/flipaa-bench); not measured"
	exit 0
fi
scratch=$(mktemp -d "${TMPDIR:-/tmp}/flipaa-stages-ir.XXXXXX") || exit 1
trap 'rm -rf "$scratch"' EXIT INT TERM

echo
echo "Kernel instructions per pixel by call (callgrind, inclusive; ${size}x$size, preset $preset, FRAME mode,"
echo "64-px tiles, default ISA; total = presample + finish_presample + render_tile)"
printf "%-9s %8s %10s %17s %12s %8s  %s\n" "callback" "create" "presample" "finish_presample" "render_tile" "total" "frame"
for cb in flat checker; do
	if ! valgrind --tool=callgrind --callgrind-out-file="$scratch/$cb.cg" "$bench" --count "$cb" \
		--sizes "$size" --preset "$preset" >"$scratch/$cb.out" 2>"$scratch/$cb.err"; then
		echo "stages-ir: the $cb run failed:" >&2
		tail -5 "$scratch/$cb.err" >&2
		exit 1
	fi
	callgrind_annotate --inclusive=yes --threshold=100 "$scratch/$cb.cg" >"$scratch/$cb.txt" 2>/dev/null
	# rows: "N (p%)  FILE:FUNCTION [OBJECT]"; the first row of each API function
	awk -v px="$((size * size))" -v cb="$cb" -v what="$(sed -n 's/^flipaa-bench --count [a-z]*: preset [^,]*, [0-9x]*, tiles [0-9]*, //p' "$scratch/$cb.out")" '
		function row(f) { return n[f] / px }
		{
			for (i = 2; i <= NF; i++)
				if (match($i, /:flipaa_(frame_create|presample|frame_finish_presample|render_tile)$/)) {
					f = substr($i, RSTART + 1)
					v = $1; gsub(",", "", v)
					if (!(f in n)) n[f] = v
				}
		}
		END {
			split("flipaa_frame_create flipaa_presample flipaa_frame_finish_presample flipaa_render_tile", want, " ")
			for (i = 1; i <= 4; i++)
				if (!(want[i] in n)) {
					printf "stages-ir: %s not in the %s profile; not measured\n", want[i], cb
					exit 1
				}
			printf "%-9s %8.1f %10.1f %17.1f %12.1f %8.1f  %s\n", cb, row("flipaa_frame_create"),
			       row("flipaa_presample"), row("flipaa_frame_finish_presample"), row("flipaa_render_tile"),
			       row("flipaa_presample") + row("flipaa_frame_finish_presample") + row("flipaa_render_tile"), what
		}' "$scratch/$cb.txt" || exit 1
done
