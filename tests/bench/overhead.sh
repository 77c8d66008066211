#!/bin/sh
# overhead.sh - the kernel's cost per pixel as a share of a POV-Ray +AM0 trace.
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
#
#   overhead.sh [--runs N] [--chess-wrapper FILE] NS_PER_PIXEL [LABEL=NS...]
#
# Renders Debian's povray-examples scenes with the stock POV-Ray
# (+AM0 -D +W320 +H240 +WT1, from a scratch directory), takes the median
# "Trace Time" of N runs, and divides it by the pixel count (one primary ray
# per pixel at +AM0) and by POV-Ray's own ray count (primary + secondary).
# NS_PER_PIXEL (from flipaa-bench) is then printed as a share of the trace
# time per pixel; further LABEL=NS figures get a share line each.  Scenes: templates/Basic_Scenes/Checkered_plane.pov (a
# cheap scene, so the share is a high estimate) and, when the wrapper is
# given and found, advanced/chess2.pov without focal blur.
#
# Environment: POVRAY_STOCK (default /usr/bin/povray), POVRAY_EXAMPLES (default
# /usr/share/povray-3.7/scenes), POVRAY_INCLUDE (default
# /usr/share/povray-3.7/include).  Exits 0 with a note if POV-Ray or the
# examples are missing (a benchmark, not a test).
set -u

runs=3
wrapper=
while [ $# -gt 0 ]; do
	case "$1" in
	--runs) runs=$2; shift 2 ;;
	--chess-wrapper) wrapper=$2; shift 2 ;;
	*) break ;;
	esac
done
if [ $# -lt 1 ]; then
	echo "usage: $0 [--runs N] [--chess-wrapper FILE] NS_PER_PIXEL [LABEL=NS...]" >&2
	exit 2
fi
ns=$1
shift
extra="$*"
povray=${POVRAY_STOCK:-/usr/bin/povray}
[ -n "$povray" ] || povray=/usr/bin/povray
examples=${POVRAY_EXAMPLES:-/usr/share/povray-3.7/scenes}
include=${POVRAY_INCLUDE:-/usr/share/povray-3.7/include}
W=320
H=240

if [ ! -x "$povray" ] || [ ! -d "$examples" ]; then
	echo "overhead: $povray or $examples not found; share of trace time not measured"
	exit 0
fi
case "$ns" in
''|-*) echo "overhead: no kernel ns/pixel figure given"; exit 0 ;;
esac

scratch=$(mktemp -d "${TMPDIR:-/tmp}/flipaa-overhead.XXXXXX") || exit 1
trap 'rm -rf "$scratch"' EXIT INT TERM

# render NAME SCENE [EXTRA...]: prints "trace_seconds rays" per run
render() {
	scene=$1
	shift
	i=0
	while [ "$i" -lt "$runs" ]; do
		( cd "$scratch" && "$povray" +I"$scene" +AM0 -D +W$W +H$H +WT1 +L"$include" "$@" \
			+O"$scratch/out.png" >"$scratch/log" 2>&1 )
		if [ $? -ne 0 ]; then
			echo "overhead: povray failed on $scene:" >&2
			tail -5 "$scratch/log" >&2
			return 1
		fi
		t=$(sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$scratch/log" | tail -1)
		rays=$(sed -n 's/^Rays: *\([0-9]*\).*/\1/p' "$scratch/log" | tail -1)
		[ -n "$t" ] && [ -n "$rays" ] || { echo "overhead: cannot parse the statistics of $scene" >&2; return 1; }
		echo "$t $rays"
		i=$((i + 1))
	done
}

report() {
	name=$1
	shift
	res=$(render "$@") || return 0
	echo "$res" | sort -n | awk -v name="$name" -v ns="$ns" -v px=$((W * H)) -v extra="$extra" '
		{ t[NR] = $1; r[NR] = $2 }
		END {
			m = (NR % 2) ? t[(NR + 1) / 2] : (t[NR / 2] + t[NR / 2 + 1]) / 2
			rays = r[1]
			nspx = m * 1e9 / px
			nsray = m * 1e9 / rays
			printf "%-16s %8.3f s %9d %8.1f %8.1f %9.3f %7.2f %%\n", name, m, rays, nspx, nsray, ns, 100 * ns / nspx
			n = split(extra, e, " ")
			for (i = 1; i <= n; i++) {
				split(e[i], kv, "=")
				if (kv[2] != "")
					printf "%-16s %-38s %9.3f %7.2f %%\n", "", "  (" kv[1] ")", kv[2], 100 * kv[2] / nspx
			}
		}'
}

echo
echo "Kernel overhead vs. stock POV-Ray +AM0 -D +W${W} +H${H} +WT1 (median trace time of $runs runs)"
printf "%-16s %10s %9s %8s %8s %9s %9s\n" "scene" "trace" "rays" "ns/px" "ns/ray" "kernel ns" "share"
report Checkered_plane "$examples/templates/Basic_Scenes/Checkered_plane.pov"
if [ -n "$wrapper" ] && [ -f "$wrapper" ] && [ -f "$examples/advanced/chess2.pov" ]; then
	case "$wrapper" in /*) ;; *) wrapper=$(pwd)/$wrapper ;; esac
	report chess2-nofocal "$wrapper" +L"$examples/advanced"
fi
echo "share = kernel ns/pixel / (trace time / pixels); target < 2 %"
