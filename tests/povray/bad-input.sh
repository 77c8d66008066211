#!/bin/sh
# Bad options must give a clear message and a nonzero exit; degenerate
# image sizes must render a correct image; nothing may crash.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
require_tool iinfo "openimageio-tools"
require_tool oiiotool "openimageio-tools"
require_tool idiff "openimageio-tools"

scene=$TEST_SCENES/edges.pov

# reject OPTION-DESCRIPTION EXPECTED-MESSAGE ARGS...
reject() {
	_what=$1
	_msg=$2
	shift 2
	render "$POVRAY_PATCHED" reject.log +I"$scene" +W16 +H12 -F "$@"
	_rc=$?
	if [ "$_rc" -eq 0 ]; then
		fail "$_what: accepted (exit 0)"
	elif [ "$_rc" -gt 128 ]; then
		fail "$_what: crashed (exit $_rc)"
	elif ! grep -q -- "$_msg" reject.log; then
		fail "$_what: exit $_rc but no message '$_msg'"
		tail -n 3 reject.log
	else
		pass "$_what rejected: $(grep -- "$_msg" reject.log | head -n 1)"
	fi
}

am_msg="Sampling_Method (+AM) must be 0, 1, 2 or 4"
reject "+AM3" "$am_msg" +A +AM3
reject "+AM5" "$am_msg" +A +AM5
reject "+AM-1" "$am_msg" +A +AM-1
reject "+AM3 without +A" "$am_msg" -A +AM3
printf 'Antialias=on\nSampling_Method=3\n' >am3.ini
reject "Sampling_Method=3 in an INI file" "$am_msg" am3.ini
reject "+APbogus" "preset 'bogus': Antialias_Preset (+AP) must be one of paper-tri, paper-quad, fast, high, tree, fast-noise, tree-noise, corners, corners-tree, hybrid" +A +AM4 +APbogus
reject "+APFAST" "Antialias_Preset (+AP)" +A +AM4 +APFAST
printf 'Antialias=on\nSampling_Method=4\nAntialias_Preset=nope\n' >preset.ini
reject "Antialias_Preset=nope in an INI file" "Antialias_Preset (+AP)" preset.ini
reject "+APtree +R1" "Antialias_Depth (+R) must be 2..5" +A +AM4 +APtree +R1
reject "+APtree +R6" "Antialias_Depth (+R) must be 2..5" +A +AM4 +APtree +R6
reject "+ATbogus" "mode 'bogus': Antialias_Threshold_Mode (+AT) must be one of frame, previous, fixed" +A +AM4 +ATbogus

# every preset and threshold mode is accepted
for preset in fast high tree paper-tri paper-quad hybrid; do
	for mode in frame previous fixed; do
		if render "$POVRAY_PATCHED" ok.log +I"$scene" +W24 +H18 +FN +Ook.png +A +AM4 +AP$preset +AT$mode; then
			pass "+AP$preset +AT$mode renders"
		else
			fail "+AP$preset +AT$mode: exit $? $(tail -n 1 ok.log)"
		fi
	done
done

# degenerate and odd sizes, with block sizes smaller and larger than the image
for size in 1x1 1x7 7x1 2x1 3x3 33x17 5x64; do
	w=${size%x*}
	h=${size#*x}
	for opts in "+ATfixed +BS4 +WT2" "+APhigh +ATframe +WT2 +BS5"; do
		# shellcheck disable=SC2086
		render "$POVRAY_PATCHED" size.log +I"$scene" +W$w +H$h +FN +Osize.png +A +AM4 $opts
		rc=$?
		if [ "$rc" -ne 0 ]; then
			fail "${size} $opts: exit $rc $(tail -n 1 size.log)"
		elif [ "$(image_size size.png)" != "$w $h" ]; then
			fail "${size} $opts: image is $(image_size size.png)"
		else
			pass "${size} $opts renders"
		fi
		rm -f size.png
	done
done

# a partial render of a single pixel in the middle of the image: POV-Ray
# writes the whole 33x17 frame, black but for pixel (16, 8).  With the fixed
# threshold (independent of the render area) that pixel must be the full
# render's, which is not black; in frame mode the window's own mean sets
# the threshold, so there only the size and the black rest are checked.
# pixel FILE OUT: pixel (16, 8) of FILE as a 1x1 image OUT
pixel() {
	oiiotool "$1" --cut 1x1+16+8 -d uint8 -o "$2"
}
oiiotool --create 1x1 3 -d uint8 -o black.png || hard_error "oiiotool cannot create an image"
if ! render "$POVRAY_PATCHED" onefull.log +I"$scene" +W33 +H17 +FN +Oonefull.png +A +AM4 +ATfixed; then
	fail "33x17 +ATfixed full render: exit $? $(tail -n 1 onefull.log)"
fi
for mode in fixed frame; do
	one=one-$mode
	if ! render "$POVRAY_PATCHED" $one.log +I"$scene" +W33 +H17 +FN +O$one.png +A +AM4 +AT$mode +SC17 +EC17 +SR9 +ER9; then
		fail "1-pixel render area, $mode: exit $? $(tail -n 1 $one.log)"
		continue
	fi
	if [ ! -s $one.png ]; then
		fail "1-pixel render area, $mode: exit 0 but no image"
		continue
	fi
	got=$(image_size $one.png)
	[ "$got" = "33 17" ] || fail "1-pixel render area, $mode: image is '$got', expected 33 17"
	pixel $one.png $one-px.png &&
		oiiotool $one-px.png --create 33x17 3 --paste +16+8 -d uint8 -o $one-only.png
	if same_pixels $one.png $one-only.png; then
		pass "1-pixel render area, $mode: 33x17, black but for pixel (16, 8)"
	else
		fail "1-pixel render area, $mode: pixels outside (16, 8) written: $(idiff $one.png $one-only.png 2>&1 | tail -n 2 | head -n 1)"
	fi
	if [ "$mode" = fixed ]; then
		pixel onefull.png full-px.png
		if same_pixels full-px.png black.png; then
			fail "1-pixel render area: pixel (16, 8) of the full render is black, the check below would prove nothing"
		elif same_pixels $one-px.png full-px.png; then
			pass "1-pixel render area, fixed: pixel (16, 8) equals the full render's"
		else
			fail "1-pixel render area, fixed: pixel (16, 8) differs from the full render's: $(idiff $one-px.png full-px.png 2>&1 | grep 'Max error')"
		fi
	fi
done

# a scene with a parse error and a missing scene file: POV-Ray's own
# message, a nonzero exit, no crash and no image
printf '#version 3.7;\nsphere { <0, 0, 0>, 1 pigment { colr rgb 1 } }\n' >parse_error.pov
for case in "parse error:parse_error.pov:Parse Error" "missing scene:no_such_scene.pov:Cannot open"; do
	what=${case%%:*}
	rest=${case#*:}
	file=${rest%%:*}
	msg=${rest#*:}
	rm -f bad.png
	render "$POVRAY_PATCHED" bad.log +I"$file" +W16 +H12 +FN +Obad.png +A +AM4
	rc=$?
	if [ "$rc" -eq 0 ] || [ "$rc" -gt 128 ]; then
		fail "$what: exit $rc"
	elif ! grep -q "$msg" bad.log; then
		fail "$what: exit $rc but no '$msg' message: $(tail -n 2 bad.log)"
	elif [ -e bad.png ]; then
		fail "$what: an image was written"
	else
		pass "$what: exit $rc, '$(grep -m 1 "$msg" bad.log | cut -c1-70)', no image"
	fi
done

# SIGINT during each pass: tests/povray/interrupt.sh

finish
