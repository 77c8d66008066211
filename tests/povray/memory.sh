#!/bin/sh
# Peak resident memory of the patched POV-Ray with +AM4 (frame and fixed
# threshold modes) against +AM0 and +AM2 on the flat scene, at 1920x1080 and
# 4096x4096 (MEMORY_SIZES overrides the list).  `make check-memory` prints
# the table and holds +AM4 to the bound flipaa.h states: over +AM0's peak,
# +AM4 may add at most its whole frame store (it gives the store back as the
# render pass goes, so the peak is lower: the presample's whole store or
# the render's shrinking store beside POV-Ray's growing image) (FLIPTRI, the default presets' pattern: 21
# bytes per pixel in frame mode, 16 per unique sample and one decision byte
# per pixel; none in the one-pass fixed mode) plus SLACK_MB for what is not
# per pixel of the frame (the encoding table, under 1 MB, the per-thread
# tile scratch, about 22 bytes per pixel of a 32x32 render block and 150 per
# column, the allocator's and the measurement's granularity).
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
[ -x /usr/bin/time ] || skip "GNU time (/usr/bin/time) is not installed"

scene=$top_srcdir/povray-scenes/own/flat.pov
STORE_BYTES_PER_PIXEL=21
SLACK_MB=16

printf '%-10s %-22s %12s %8s %12s\n' size method "peak RSS MB" "x +AM0" "bound MB"
for size in ${MEMORY_SIZES:-1920x1080 4096x4096}; do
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
		# the bound in KB over +AM0's peak, for the +AM4 rows
		case "$m" in
			*AM4*ATfixed) store=0 ;;
			*AM4*) store=$((w * h * STORE_BYTES_PER_PIXEL)) ;;
			*) store= ;;
		esac
		if [ -n "$store" ]; then
			bound=$((base + (store + SLACK_MB * 1024 * 1024) / 1024))
		else
			bound=
		fi
		awk -v s="$size" -v m="$m" -v kb="$kb" -v b="$base" -v bd="$bound" 'BEGIN {
			printf "%-10s %-22s %12.1f %8.2f %12s\n", s, m, kb / 1024.0, kb / b, bd == "" ? "-" : sprintf("%.1f", bd / 1024.0) }'
		if [ -n "$bound" ] && [ "$kb" -gt "$bound" ]; then
			fail "$size $m: peak RSS $((kb / 1024)) MB over the bound $((bound / 1024)) MB (+AM0 $((base / 1024)) MB + $((store / 1048576)) MB frame store + $SLACK_MB MB)"
		fi
	done
done
finish
