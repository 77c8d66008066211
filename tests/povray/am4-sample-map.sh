#!/bin/sh
# Antialias_Sample_Map=file.png with +AM4: a one-channel PNG of the image's
# size whose mean, times the largest count the statistics name, equals the
# samples averaged per pixel (3 shared primaries + the extra rays per pixel
# of the statistics); a file that cannot be opened or written (a missing
# directory, /dev/full) is reported and the image is still written.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
require_tool oiiotool

scene=$TEST_SCENES/edges.pov

if render "$POVRAY_PATCHED" map.log +I"$scene" +W96 +H72 +FN +Oimg.png +A0.3 +AM4 +APpaper-tri Antialias_Sample_Map=map.png; then
	most=$(sed -n 's/^Sample map: written to map.png (white = \([0-9]*\) samples)/\1/p' map.log)
	extra=$(sed -n 's/^Rays\/Pxl: *[0-9.]* (primary [0-9.]*, extra \([0-9.]*\))$/\1/p' map.log | head -n 1)
	size=$(image_size map.png)
	chans=$(oiiotool --info -v map.png 2>/dev/null | grep -c 'channel list: Y')
	# "Stats Avg: 17893.26 (of 65535)" -> the mean grey level in 0..1
	mean=$(oiiotool map.png --printstats 2>/dev/null | sed -n 's/.*Stats Avg: *\([0-9.e+-]*\) *(of \([0-9]*\)).*/\1 \2/p' | head -n 1 |
	       awk '{ if ($2 > 0) printf "%.6f", $1 / $2 }')
	if [ -z "$most" ] || [ -z "$mean" ] || [ -z "$extra" ]; then
		fail "sample map: statistics or map missing (most '$most', mean '$mean', extra '$extra')"
	elif [ "$size" != "96 72" ] || [ "$chans" -ne 1 ]; then
		fail "sample map: size $size, grey channel lines $chans"
	else
		# grey levels are rounded: allow one 8-bit level
		ok=$(awk -v m="$mean" -v w="$most" -v e="$extra" 'BEGIN { d = m * w - (3 + e); if (d < 0) d = -d; print (d <= w / 255.0) ? 1 : 0 }')
		if [ "$ok" = 1 ]; then
			pass "sample map: 96x72 grey, mean $mean x $most = 3 + $extra samples per pixel"
		else
			fail "sample map: mean $mean x $most differs from 3 + $extra"
		fi
	fi
else
	fail "render with a sample map failed: $(tail -n 1 map.log)"
fi

for target in no-such-dir/map.png /dev/full; do
	rm -f img2.png
	if render "$POVRAY_PATCHED" bad.log +I"$scene" +W48 +H36 +FN +Oimg2.png +A0.3 +AM4 Antialias_Sample_Map=$target; then
		if grep -q "^Sample map: NOT written to $target: " bad.log && [ -s img2.png ]; then
			pass "sample map to $target: $(sed -n 's/^Sample map: //p' bad.log); image written"
		else
			fail "sample map to $target: no message or no image"
		fi
	else
		fail "sample map to $target: the render failed: $(tail -n 1 bad.log)"
	fi
done

finish
