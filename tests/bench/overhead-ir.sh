#!/bin/sh
# overhead-ir.sh - libflipaa's own instructions in a POV-Ray +AM4 render, as
# a share of the scene's +AM0 trace: the kernel's overhead as a count that
# does not move between runs (overhead.sh gives the timed estimate).
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
#
#   overhead-ir.sh --povray-dir DIR --src SRCDIR [--size WxH] [--chess-size WxH]
#                  [--chess-wrapper FILE] [--options "+A0.3 ..."]
#
# DIR is the build with debug information (make povray-prof:
# build/povray-prof), SRCDIR libflipaa's sources as it was compiled from.  A
# function is libflipaa's when some of its instructions come from a file
# under SRCDIR (the compiler's .isra/.part clones count with their
# function, and so do the SSE intrinsics' lines inlined into it).  For each
# scene, under
# valgrind --tool=cachegrind --cache-sim=no (instructions executed, "I refs"):
#     a 1x1 +AM0 render (parsing and start-up, subtracted from both),
#     a 1x1 +AM4 render (what a frame costs +AM4 whatever its size),
#     +AM0 at the size (the trace),
#     +AM4 with the options (default +A0.3) at the same size;
# printed: +AM0's and +AM4's instructions less the 1x1 render's, libflipaa's
# instructions in the +AM4 render (per pixel and as a share of the +AM0
# trace; the goal of issue 13 is 3 % on Checkered_plane), its five dearest
# functions, and the per-frame cost: +AM4 less +AM0 at 1x1, with the part
# in libm (the encoding table's powf calls, which the sum of libflipaa's
# own functions leaves out) and the share with that part added.  Scenes:
# Debian's templates/Basic_Scenes/Checkered_plane.pov (cheap rays: the
# kernel's worst share) and, when the wrapper is given, advanced/chess2.pov
# without focal blur at --chess-size (default 160x120: its rays are dear,
# and slow under valgrind).
#
# Environment: POVRAY_EXAMPLES (default /usr/share/povray-3.7/scenes).
# A benchmark, not a test: exits 0 with a note when valgrind, the build or
# the examples are missing.
set -u

dir=
src=
size=320x240
chess_size=160x120
wrapper=
options="+A0.3"
while [ $# -gt 0 ]; do
	case "$1" in
	--povray-dir) dir=$2; shift 2 ;;
	--src) src=$2; shift 2 ;;
	--size) size=$2; shift 2 ;;
	--chess-size) chess_size=$2; shift 2 ;;
	--chess-wrapper) wrapper=$2; shift 2 ;;
	--options) options=$2; shift 2 ;;
	*) echo "usage: $0 --povray-dir DIR --src SRCDIR [--size WxH] [--chess-size WxH] [--chess-wrapper FILE] [--options OPTS]" >&2
	   exit 2 ;;
	esac
done
for s in "$size" "$chess_size"; do
	case "$s" in
	[1-9]*x[1-9]*) ;;
	*) echo "overhead-ir: size '$s' is not WxH (for example 320x240)" >&2; exit 2 ;;
	esac
done
examples=${POVRAY_EXAMPLES:-/usr/share/povray-3.7/scenes}
bin=$dir/povray-3.7.0.10/unix/povray
if [ -z "$dir" ] || [ ! -x "$bin" ]; then
	echo "overhead-ir: no unstripped POV-Ray under '$dir' (make povray-prof builds build/povray-prof); not measured"
	exit 0
fi
if [ -z "$src" ] || [ ! -f "$src/flipaa.h" ]; then
	echo "overhead-ir: libflipaa's sources '$src' not found; not measured"
	exit 0
fi
src=$(cd "$src" && pwd -P)
for t in valgrind cg_annotate python3; do
	command -v "$t" >/dev/null 2>&1 || { echo "overhead-ir: $t not found; not measured"; exit 0; }
done
if [ ! -d "$examples" ]; then
	echo "overhead-ir: examples $examples not found; not measured"
	exit 0
fi
case "$dir" in /*) ;; *) dir=$(pwd)/$dir; bin=$dir/povray-3.7.0.10/unix/povray ;; esac

scratch=$(mktemp -d "${TMPDIR:-/tmp}/flipaa-overhead-ir.XXXXXX") || exit 1
trap 'rm -rf "$scratch"' EXIT INT TERM

# count TAG SCENE W H OPTIONS...: runs cachegrind, leaves $scratch/TAG.cg
# (sh has no local variables: its names are its own)
count() {
	c_tag=$1 c_scene=$2 c_w=$3 c_h=$4
	shift 4
	( cd "$scratch" && POVINI=$dir/etc/povray.ini valgrind --tool=cachegrind --cache-sim=no \
		--cachegrind-out-file="$scratch/$c_tag.cg" "$bin" +I"$c_scene" +W"$c_w" +H"$c_h" +WT1 -D -GA \
		"$@" +O"$scratch/$c_tag.png" >"$scratch/$c_tag.log" 2>&1 )
	if [ $? -ne 0 ] || [ ! -s "$scratch/$c_tag.cg" ]; then
		echo "overhead-ir: the $c_tag render of $c_scene failed:" >&2
		tail -5 "$scratch/$c_tag.log" >&2
		return 1
	fi
}

report() {
	name=$1 scene=$2 sz=$3
	shift 3
	w=${sz%x*} h=${sz#*x}
	count one "$scene" 1 1 +AM0 "$@" && count one4 "$scene" 1 1 +AM4 $options "$@" &&
		count am0 "$scene" "$w" "$h" +AM0 "$@" &&
		count am4 "$scene" "$w" "$h" +AM4 $options "$@" || return 0
	for t in one one4 am0 am4; do
		cg_annotate --threshold=0 "$scratch/$t.cg" >"$scratch/$t.txt" 2>/dev/null || {
			echo "overhead-ir: cg_annotate failed on the $t render" >&2; return 0; }
	done
	python3 - "$scratch" "$name" "$w" "$h" "$src" <<'EOF'
import os, re, sys
d, name, w, h, src = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
def load(tag):
    # cg_annotate's rows: "N (p%)  FILE:FUNCTION"; C function names only
    total, rows = None, []
    for line in open('%s/%s.txt' % (d, tag)):
        m = re.match(r'\s*([\d,]+)(?:\s+\([^)]*\))?\s+(PROGRAM TOTALS|[^\s:]+):([A-Za-z_][A-Za-z0-9_.]*)\s*$', line) \
            or re.match(r'\s*([\d,]+)(?:\s+\([^)]*\))?\s+(PROGRAM TOTALS)\s*$', line)
        if not m:
            continue
        n = int(m.group(1).replace(',', ''))
        if m.group(2) == 'PROGRAM TOTALS':
            total = n
            continue
        rows.append((n, m.group(2), m.group(3).split('.')[0]))
    lib = set(fn for n, f, fn in rows if os.path.realpath(f).startswith(src + os.sep))
    funcs = {}
    for n, f, fn in rows:
        if fn in lib:
            funcs[fn] = funcs.get(fn, 0) + n
    # glibc's libm (its sources are under sysdeps/ieee754)
    libm = sum(n for n, f, fn in rows if '/sysdeps/ieee754/' in f)
    return total, funcs, libm
one, _, m1 = load('one')
one4, _, m14 = load('one4')
am0, _, _ = load('am0')
am4, f4, _ = load('am4')
if None in (one, one4, am0, am4):
    print('overhead-ir: no PROGRAM TOTALS in the counts')
    sys.exit(0)
trace0, trace4, kern = am0 - one, am4 - one, sum(f4.values())
px = w * h
top = ', '.join('%s %.1f M' % (k, v / 1e6) for k, v in sorted(f4.items(), key=lambda kv: -kv[1])[:5])
print('%-16s %9s %10.2f %10.2f %8.2fx %10.2f %8.0f %7.2f %%' %
      (name, '%dx%d' % (w, h), trace0 / 1e6, trace4 / 1e6, trace4 / trace0, kern / 1e6, kern / px, 100.0 * kern / trace0))
print('%-16s dearest: %s' % ('', top))
# what a frame costs whatever its size: the encoding table (its powf calls
# are libm's, outside the sum above) and the set-up, seen at 1x1
table_libm = m14 - m1
print('%-16s per frame at any size (+AM4 less +AM0 at 1x1): %.2f M, %.2f M of it in libm '
      '(the encoding table); the share with that libm: %.2f %%' %
      ('', (one4 - one) / 1e6, table_libm / 1e6, 100.0 * (kern + table_libm) / trace0))
EOF
}

echo
echo "libflipaa's instructions in +AM4 $options vs. the +AM0 trace (cachegrind I refs less a 1x1 render's, +WT1)"
printf "%-16s %9s %10s %10s %9s %10s %8s %9s\n" "scene" "size" "+AM0 M" "+AM4 M" "ratio" "kernel M" "k/px" "share"
report Checkered_plane "$examples/templates/Basic_Scenes/Checkered_plane.pov" "$size"
if [ -n "$wrapper" ] && [ -f "$wrapper" ] && [ -f "$examples/advanced/chess2.pov" ]; then
	case "$wrapper" in /*) ;; *) wrapper=$(pwd)/$wrapper ;; esac
	report chess2-nofocal "$wrapper" "$chess_size" +L"$examples/advanced"
fi
echo "share = libflipaa's instructions / the +AM0 trace's; goal (issue 13): at most 3 % on Checkered_plane"
