#!/bin/sh
# Peak resident memory of the patched POV-Ray with +AM4 (frame and fixed
# threshold modes) against +AM0 and +AM2 on the flat scene, at 1920x1080 and
# 4096x4096.  A measurement, not a test: `make check-memory` prints the
# table; nothing is asserted except that every render succeeds.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
[ -x /usr/bin/time ] || skip "GNU time (/usr/bin/time) is not installed"

scene=$top_srcdir/povray-scenes/own/flat.pov

printf '%-10s %-22s %12s %8s\n' size method "peak RSS MB" "x +AM0"
for size in 1920x1080 4096x4096; do
	w=${size%x*}
	h=${size#*x}
	base=
	for m in "-A" "+A0.3 +AM2" "+A0.3 +AM4" "+A0.3 +AM4 +ATfixed"; do
		# shellcheck disable=SC2086
		if ! /usr/bin/time -f %M -o rss.txt "$POVRAY_PATCHED" +I"$scene" +W$w +H$h $m -D +FN +Oo.png +WT2 >render.log 2>&1; then
			fail "$size $m: render failed: $(tail -n 1 render.log)"
			continue
		fi
		kb=$(tail -n 1 rss.txt)
		[ -n "$base" ] || base=$kb
		awk -v s="$size" -v m="$m" -v kb="$kb" -v b="$base" 'BEGIN { printf "%-10s %-22s %12.1f %8.2f\n", s, m, kb / 1024.0, kb / b }'
	done
done
finish
