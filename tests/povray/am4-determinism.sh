#!/bin/sh
# +AM4 must not depend on how the frame is split up: the same pixels for
# one or two threads, for render blocks of 8, 16 and 32 pixels, and (with
# the fixed threshold, which does not depend on the render area) for a full
# render and partial renders (+SR/+ER rows, +SC/+EC columns, odd borders so
# pixel parity is exercised) stitched together.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
require_tool idiff "openimageio-tools"
require_tool oiiotool "openimageio-tools"

scene=$TEST_SCENES/edges.pov
W=96
H=72
am4() { # tag args...
	_tag=$1
	shift
	render "$POVRAY_FLIPAA" "$_tag.log" +I"$scene" +W$W +H$H +FN +O"$_tag.png" +A0.3 +AM4 "$@" ||
		{ fail "$_tag: render failed: $(tail -n 1 "$_tag.log")"; return 1; }
}
same() { # a b what
	if same_pixels "$1.png" "$2.png"; then pass "$3"; else fail "$3: pixels differ"; fi
}

for preset in fast high; do
	for mode in frame fixed; do
		t=$preset-$mode
		am4 "$t-wt1" +AP$preset +AT$mode +WT1 || continue
		am4 "$t-wt2" +AP$preset +AT$mode +WT2 &&
			same "$t-wt1" "$t-wt2" "$preset $mode: +WT1 = +WT2"
		for bs in 8 16; do
			am4 "$t-bs$bs" +AP$preset +AT$mode +WT2 +BS$bs &&
				same "$t-wt2" "$t-bs$bs" "$preset $mode: +BS32 = +BS$bs"
		done
	done
done

# the kernel must actually have refined something, or the checks above
# would hold for any method
if grep -q "Refined: *0 " fast-frame-wt1.log; then
	fail "fast frame: no pixel refined, the scene does not exercise +AM4"
fi
# and +AM4 must differ from no anti-aliasing
render "$POVRAY_FLIPAA" noaa.log +I"$scene" +W$W +H$H +FN +Onoaa.png -A
if same_pixels noaa.png fast-frame-wt1.png; then
	fail "+AM4 image equals the image without anti-aliasing"
fi

# full render vs stitched partial renders, fixed threshold
full=fast-fixed-wt2
am4 rows1 +APfast +ATfixed +SR1 +ER23 &&
am4 rows2 +APfast +ATfixed +SR24 +ER51 +BS8 &&
am4 rows3 +APfast +ATfixed +SR52 +ER$H +WT1 &&
	oiiotool rows1.png rows2.png --add rows3.png --add -d uint8 -o rows.png &&
	same "$full" rows "full render = stitched +SR/+ER strips"
am4 cols1 +APfast +ATfixed +SC1 +EC37 &&
am4 cols2 +APfast +ATfixed +SC38 +EC$W +BS16 &&
	oiiotool cols1.png cols2.png --add -d uint8 -o cols.png &&
	same "$full" cols "full render = stitched +SC/+EC strips"
# a strip alone must not be the whole image (the stitching must mean something)
if same_pixels "$full.png" rows2.png; then
	fail "a partial render equals the full render"
fi

finish
