#!/bin/sh
# The render statistics of +AM4: POV-Ray's Pixels + Samples must equal the
# kernel's primary + extra rays (every camera ray counted once), the
# threshold and refinement lines must be there, and in frame mode FLIPTRI
# must trace close to 1.25 primary rays per pixel (each shared sample once).
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched

scene=$TEST_SCENES/edges.pov

line_numbers() { # log prefix -> the numbers on the first line starting with prefix
	grep "^$2" "$1" | head -n 1 | tr -c '0-9.\n' ' '
}

for run in "paper-tri frame" "fast frame" "high fixed" "fast previous"; do
	set -- $run
	preset=$1
	mode=$2
	log=$preset-$mode.log
	if ! render "$POVRAY_PATCHED" "$log" +I"$scene" +W96 +H72 +FN +Oout.png +A0.3 +AM4 +AP$preset +AT$mode +WT2; then
		fail "$preset $mode: render failed: $(tail -n 1 "$log")"
		continue
	fi
	set -- $(line_numbers "$log" "Pixels:")
	pixels=${1:-0}
	samples=${2:-0}
	set -- $(line_numbers "$log" "Primary:")
	primary=${1:-0}
	extra=${2:-0}
	set -- $(line_numbers "$log" "AA Pixels:")
	aapixels=${1:-0}
	refined=${2:-0}
	if [ "$pixels" = 0 ] || [ "$primary" = 0 ]; then
		fail "$preset $mode: statistics lines missing"
		grep -A8 "^Pixels:" "$log"
		continue
	fi
	if [ $((pixels + samples)) -eq $((primary + extra)) ]; then
		pass "$preset $mode: Pixels + Samples = $((pixels + samples)) = Primary + Extra"
	else
		fail "$preset $mode: Pixels + Samples = $((pixels + samples)), Primary + Extra = $((primary + extra))"
	fi
	[ "$aapixels" -eq $((96 * 72)) ] || fail "$preset $mode: AA Pixels $aapixels, expected $((96 * 72))"
	[ "$refined" -gt 0 ] || fail "$preset $mode: no pixel refined"
	[ "$refined" -lt "$aapixels" ] || fail "$preset $mode: every pixel refined"
	grep -q "^Adaptive AA (Method 4): preset $preset, threshold ($mode) [0-9]" "$log" ||
		fail "$preset $mode: no threshold line"
	# each label once: "Refined: n (share)   Escalated: n (share)" and
	# "Rays/Pxl: r (primary a, extra b)", with r = a + b = rays / pixels
	grep -q "^AA Pixels: *$aapixels   Refined: *$refined ([0-9.]*%)   Escalated: [0-9]* ([0-9.]*%)\$" "$log" ||
		fail "$preset $mode: AA Pixels line not 'AA Pixels: n   Refined: n (s%)   Escalated: n (s%)'"
	set -- $(line_numbers "$log" "Rays/Pxl:")
	want=$(awk -v p="$primary" -v e="$extra" -v n="$aapixels" \
		'BEGIN { printf "%.3f %.3f %.3f", (p + e) / n, p / n, e / n }')
	if [ "$*" = "$want" ] && grep -q "^Rays/Pxl: *[0-9.]* (primary [0-9.]*, extra [0-9.]*)\$" "$log"; then
		pass "$preset $mode: Rays/Pxl $1 (primary $2, extra $3)"
	else
		fail "$preset $mode: Rays/Pxl line '$(grep "^Rays/Pxl:" "$log")', expected numbers $want"
	fi
	[ "$(grep -c "Rays/Pxl" "$log")" -eq 1 ] || fail "$preset $mode: more than one Rays/Pxl label"
	# progress: the presample pass of frame mode has its own line and count
	# (like the radiosity pretrace), then the render pass counts from 0
	tr '\r' '\n' <"$log" | grep -E '^(Performing AA presample:|Rendered) ' >progress.txt
	first_render=$(grep -n '^Rendered ' progress.txt | head -n 1 | cut -d: -f1)
	last_presample=$(grep -n '^Performing AA presample' progress.txt | tail -n 1 | cut -d: -f1)
	total=$((96 * 72))
	if [ "$mode" = frame ]; then
		grep -q "of which AA presample" "$log" || fail "$preset $mode: no presample time line"
		if [ -n "$last_presample" ] && [ -n "$first_render" ] && [ "$last_presample" -lt "$first_render" ] &&
			grep -q "^Performing AA presample: $total of $total pixels (100%)" progress.txt; then
			pass "$preset $mode: presample progress on its own lines, up to $total of $total, before the render pass"
		else
			fail "$preset $mode: presample progress missing or mixed with the render pass: $(tr '\n' '|' <progress.txt)"
		fi
	elif [ -n "$last_presample" ]; then
		fail "$preset $mode: presample progress in a one-pass mode"
	fi
	grep -q "^Rendered $total of $total pixels (100%)" progress.txt ||
		fail "$preset $mode: render progress does not reach $total of $total"
	if [ "$preset" = paper-tri ] && [ "$mode" = frame ]; then
		# every unique FLIPTRI sample once: per 2x2 block one corner and eight
		# edge samples shared by two blocks (1.25 per pixel), plus the half
		# of the edge samples on the image border that has no neighbour:
		# W*H*5/4 + W + H for even W and H
		expect=$((96 * 72 * 5 / 4 + 96 + 72))
		if [ "$primary" -eq "$expect" ]; then
			pass "paper-tri frame: $primary primary rays for $aapixels pixels, each shared sample traced once"
		else
			fail "paper-tri frame: $primary primary rays for $aapixels pixels, expected $expect"
		fi
	fi
done

# threshold mode "previous" carries the mean gradient from one animation
# frame to the next: the scene does not move, so frame 2 must use the
# threshold frame mode computes, and frame 1 (no previous frame) uses +A
# (+A0.9: a cap high enough that the frame mode's threshold stays below it)
thresholds() { # log -> the thresholds of its frames, one a line
	sed -n 's/^Adaptive AA (Method 4): .*threshold ([a-z]*) \([0-9.]*\),.*/\1/p' "$1"
}
render "$POVRAY_PATCHED" prev.log +I"$scene" +W64 +H48 +FN +Oprev.png +A0.9 +AM4 +ATprevious +KFI1 +KFF2 &&
render "$POVRAY_PATCHED" frame.log +I"$scene" +W64 +H48 +FN +Oframe.png +A0.9 +AM4 +ATframe
prev1=$(thresholds prev.log | sed -n 1p)
prev2=$(thresholds prev.log | sed -n 2p)
frame=$(thresholds frame.log | sed -n 1p)
if [ "$prev1" = 0.90000 ] && [ -n "$frame" ] && [ "$prev2" = "$frame" ] && [ "$frame" != 0.90000 ]; then
	pass "previous mode: frame 1 threshold $prev1 (+A), frame 2 $prev2 = frame mode $frame"
else
	fail "previous mode: frame 1 '$prev1', frame 2 '$prev2', frame mode '$frame'"
fi

finish
