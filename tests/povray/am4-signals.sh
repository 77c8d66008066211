#!/bin/sh
# The first-hit signals of +AM4 (patches/0009) do what they say, and only
# when asked:
# - +AO (Antialias_Object_Edges): in same_colour.pov every ray is the same
#   grey, so nothing is refined without it; with it the pixels on the
#   boxes' borders are, and the image stays the same grey;
# - +AX (Antialias_Texture_Gradient): in busy_texture.pov (a sub-pixel
#   checker under one light, a sphere's shadow across it) it refines under
#   half the pixels the colours alone refine; without the shadow it refines
#   (nearly) none, with it at least a pixel per column more (the edge);
# - with either on, the image does not depend on +WT or the block size;
# - a bad value is an error naming the option.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
require_tool idiff "openimageio-tools"

W=96
H=72
am4() { # tag scene args...
	_tag=$1
	_scene=$2
	shift 2
	render "$POVRAY_PATCHED" "$_tag.log" +I"$TEST_SCENES/$_scene.pov" +W$W +H$H +FN +O"$_tag.png" +A0.3 +AM4 "$@" ||
		{ fail "$_tag: render failed: $(tail -n 1 "$_tag.log")"; return 1; }
}
refined() { # log: the number of refined pixels
	sed -n 's/^AA Pixels: *[0-9]* *Refined: *\([0-9]*\) .*/\1/p' "$1"
}
same() { # a b what
	if same_pixels "$1.png" "$2.png"; then pass "$3"; else fail "$3: pixels differ"; fi
}

# object edges
if am4 obj-off same_colour && am4 obj-on same_colour +AO && am4 obj-ini same_colour Antialias_Object_Edges=on; then
	off=$(refined obj-off.log)
	on=$(refined obj-on.log)
	if [ "$off" = 0 ] && [ "${on:-0}" -gt 0 ]; then
		pass "same_colour: refined $off pixels without +AO, $on with it"
	else
		fail "same_colour: refined '$off' pixels without +AO and '$on' with it (want 0 and more)"
	fi
	# the pixels whose own samples straddle a border (their 2x2 block mates
	# are refined with them)
	edge=$(sed -n 's/^Signals:  object edges \([0-9]*\) (.*, texture-quiet off$/\1/p' obj-on.log)
	if [ "${edge:-0}" -gt 0 ] && [ "$edge" -le "${on:-0}" ]; then
		pass "+AO: the statistics count $edge of the $on refined pixels for the object signal alone"
	else
		fail "+AO: object-edge count '$edge' (refined $on): $(grep '^Signals' obj-on.log)"
	fi
	grep -q "^Signals" obj-off.log && fail "no +AO: a Signals line"
	same obj-off obj-on "same_colour: +AO refines only same-coloured samples, the image stays"
	same obj-on obj-ini "Antialias_Object_Edges=on = +AO"
fi

# texture-aware gradient
if am4 tex-off busy_texture Declare=Shadow=1 && am4 tex-on busy_texture Declare=Shadow=1 +AX &&
   am4 tex-noshadow busy_texture Declare=Shadow=0 +AX; then
	off=$(refined tex-off.log)
	on=$(refined tex-on.log)
	quiet=$(refined tex-noshadow.log)
	if [ "${on:-0}" -gt 0 ] && [ $((2 * ${on:-0})) -lt "${off:-0}" ]; then
		pass "busy_texture: refined $on pixels with +AX, under half the $off without"
	else
		fail "busy_texture: refined '$on' pixels with +AX and '$off' without (want under half, and some)"
	fi
	# without the shadow the texture alone refines under 1% of the pixels;
	# the shadow's edge (a curve across the frame) adds at least W pixels
	if [ $((100 * ${quiet:-99999})) -lt $((W * H)) ] && [ "${on:-0}" -ge $((${quiet:-0} + W)) ]; then
		pass "busy_texture +AX: $quiet pixels refined without the shadow, $on with it"
	else
		fail "busy_texture +AX: '$quiet' pixels refined without the shadow, '$on' with it (want under 1%, and $W more)"
	fi
	grep -q "^Signals:  object edges off, texture-quiet [1-9]" tex-on.log &&
		pass "+AX: the statistics count the pixels it left unrefined" ||
		fail "+AX: no texture-quiet count: $(grep '^Signals' tex-on.log)"
fi

# independent of threads and block size with both on
for scene in same_colour busy_texture edges; do
	am4 "$scene-wt1" "$scene" +AO +AX +WT1 +BS32 &&
	am4 "$scene-wt2" "$scene" +AO +AX +WT2 +BS8 &&
		same "$scene-wt1" "$scene-wt2" "$scene +AO +AX: +WT1 +BS32 = +WT2 +BS8"
	am4 "$scene-fixed-wt1" "$scene" +AO +AX +ATfixed +WT1 +BS16 &&
	am4 "$scene-fixed-wt2" "$scene" +AO +AX +ATfixed +WT2 +BS64 &&
		same "$scene-fixed-wt1" "$scene-fixed-wt2" "$scene +AO +AX +ATfixed: +WT1 +BS16 = +WT2 +BS64"
done

# bad values
for opt in Antialias_Object_Edges=maybe Antialias_Texture_Gradient=2x; do
	if render "$POVRAY_PATCHED" bad.log +I"$TEST_SCENES/edges.pov" +W8 +H8 -F +A0.3 +AM4 "$opt"; then
		fail "$opt: accepted"
	elif grep -qi "${opt%%=*}" bad.log; then
		pass "$opt: an error naming the option"
	else
		fail "$opt: error without the option's name: $(tail -n 3 bad.log)"
	fi
done

finish
