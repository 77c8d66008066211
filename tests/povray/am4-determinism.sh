#!/bin/sh
# +AM4 must not depend on how the frame is split up: the same pixels for
# 1, 2 and 4 threads, for render blocks of 8, 16, 32 and 64 pixels, and (with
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
	render "$POVRAY_PATCHED" "$_tag.log" +I"$scene" +W$W +H$H +FN +O"$_tag.png" +A0.3 +AM4 "$@" ||
		{ fail "$_tag: render failed: $(tail -n 1 "$_tag.log")"; return 1; }
}
same() { # a b what
	if same_pixels "$1.png" "$2.png"; then pass "$3"; else fail "$3: pixels differ"; fi
}

# the matrix +WT1/2/4 x +BS8/16/32/64 for the default preset in both
# threshold modes, against +WT1 +BS32; the high preset at the extremes
for mode in frame fixed; do
	ref=fast-$mode-wt1-bs32
	am4 "$ref" +APfast +AT$mode +WT1 +BS32 || continue
	for wt in 1 2 4; do
		for bs in 8 16 32 64; do
			t=fast-$mode-wt$wt-bs$bs
			[ "$t" = "$ref" ] && continue
			am4 "$t" +APfast +AT$mode +WT$wt +BS$bs &&
				same "$ref" "$t" "fast $mode: +WT1 +BS32 = +WT$wt +BS$bs"
		done
	done
	am4 high-$mode-wt1 +APhigh +AT$mode +WT1 +BS32 &&
	am4 high-$mode-wt4 +APhigh +AT$mode +WT4 +BS8 &&
		same high-$mode-wt1 high-$mode-wt4 "high $mode: +WT1 +BS32 = +WT4 +BS8"
	# the tree shares points between pixels, and between blocks only by
	# tracing them in both
	am4 tree-$mode-wt1 +APtree +AT$mode +WT1 +BS32 &&
	am4 tree-$mode-wt4 +APtree +AT$mode +WT4 +BS8 &&
		same tree-$mode-wt1 tree-$mode-wt4 "tree $mode: +WT1 +BS32 = +WT4 +BS8"
	# the corners base: every corner shared by four pixels, across blocks;
	# hybrid: fast's pixels and the tree's side by side
	for p in corners corners-tree hybrid; do
		am4 $p-$mode-wt1 +AP$p +AT$mode +WT1 +BS32 &&
		am4 $p-$mode-wt4 +AP$p +AT$mode +WT4 +BS8 &&
			same $p-$mode-wt1 $p-$mode-wt4 "$p $mode: +WT1 +BS32 = +WT4 +BS8"
	done
done

# the kernel must actually have refined something, or the checks above
# would hold for any method
refined=$(sed -n 's/.*Refined: *\([0-9][0-9]*\).*/\1/p' fast-frame-wt1-bs32.log | head -n 1)
if [ "${refined:-0}" -eq 0 ]; then
	fail "fast frame: no pixel refined (Refined: '${refined}'), the scene does not exercise +AM4"
fi
# and +AM4 must differ from no anti-aliasing (both renders must have
# worked, or a failed one would pass as "differs")
if ! render "$POVRAY_PATCHED" noaa.log +I"$scene" +W$W +H$H +FN +Onoaa.png -A; then
	fail "no-AA render failed: $(tail -n 1 noaa.log)"
elif [ ! -s noaa.png ] || [ ! -s fast-frame-wt1-bs32.png ]; then
	fail "no image to compare: noaa.png or fast-frame-wt1-bs32.png missing"
elif same_pixels noaa.png fast-frame-wt1-bs32.png; then
	fail "+AM4 image equals the image without anti-aliasing"
else
	pass "+AM4 differs from no anti-aliasing"
fi

# full render vs four stitched strips (+SR/+ER), fixed threshold, each
# strip with other threads and blocks; odd borders exercise pixel parity
full=fast-fixed-wt1-bs32
am4 rows1 +APfast +ATfixed +SR1 +ER17 +WT2 &&
am4 rows2 +APfast +ATfixed +SR18 +ER36 +BS8 +WT4 &&
am4 rows3 +APfast +ATfixed +SR37 +ER51 +WT1 +BS64 &&
am4 rows4 +APfast +ATfixed +SR52 +ER$H +WT2 +BS16 &&
	oiiotool rows1.png rows2.png --add rows3.png --add rows4.png --add -d uint8 -o rows.png &&
	same "$full" rows "full render = 4 stitched +SR/+ER strips"
am4 cols1 +APfast +ATfixed +SC1 +EC37 &&
am4 cols2 +APfast +ATfixed +SC38 +EC$W +BS16 &&
	oiiotool cols1.png cols2.png --add -d uint8 -o cols.png &&
	same "$full" cols "full render = stitched +SC/+EC strips"
am4 trows1 +APtree +ATfixed +SR1 +ER17 +WT2 &&
am4 trows2 +APtree +ATfixed +SR18 +ER36 +BS8 +WT4 &&
am4 trows3 +APtree +ATfixed +SR37 +ER51 +WT1 +BS64 &&
am4 trows4 +APtree +ATfixed +SR52 +ER$H +WT2 +BS16 &&
	oiiotool trows1.png trows2.png --add trows3.png --add trows4.png --add -d uint8 -o trows.png &&
	same tree-fixed-wt1 trows "tree: full render = 4 stitched +SR/+ER strips"
am4 crows1 +APcorners +ATfixed +SR1 +ER17 +WT2 &&
am4 crows2 +APcorners +ATfixed +SR18 +ER36 +BS8 +WT4 &&
am4 crows3 +APcorners +ATfixed +SR37 +ER$H +WT1 +BS64 &&
	oiiotool crows1.png crows2.png --add crows3.png --add -d uint8 -o crows.png &&
	same corners-fixed-wt1 crows "corners: full render = 3 stitched +SR/+ER strips"
am4 hrows1 +APhybrid +ATfixed +SR1 +ER17 +WT2 &&
am4 hrows2 +APhybrid +ATfixed +SR18 +ER36 +BS8 +WT4 &&
am4 hrows3 +APhybrid +ATfixed +SR37 +ER$H +WT1 +BS64 &&
	oiiotool hrows1.png hrows2.png --add hrows3.png --add -d uint8 -o hrows.png &&
	same hybrid-fixed-wt1 hrows "hybrid: full render = 3 stitched +SR/+ER strips"
# a strip alone must not be the whole image (the stitching must mean something)
if same_pixels "$full.png" rows2.png; then
	fail "a partial render equals the full render"
fi

finish
