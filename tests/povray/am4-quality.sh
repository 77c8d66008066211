#!/bin/sh
# +AM4 must actually anti-alias: against a dense reference (+AM1 +A0.0 +R6
# -J: every pixel 6x6 + centre), each preset's image must be much closer
# than the image without anti-aliasing.  A shim that traced the wrong
# positions, mixed up channels or lost refinement samples would fail this
# while still being deterministic.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
require_tool idiff "openimageio-tools"

scene=$TEST_SCENES/edges.pov
size="+W96 +H72"

rms() { # reference image -> RMS error
	idiff -v -fail 1 -warn 1 "$1" "$2" 2>/dev/null | sed -n 's/.*RMS error = \([0-9.e+-]*\).*/\1/p' | head -n 1
}

# shellcheck disable=SC2086
render "$POVRAY_PATCHED" ref.log +I"$scene" $size +FN +Oref.png +A0.0 +AM1 +R6 -J ||
	hard_error "reference render failed: $(tail -n 1 ref.log)"
# shellcheck disable=SC2086
render "$POVRAY_PATCHED" noaa.log +I"$scene" $size +FN +Onoaa.png -A ||
	hard_error "render without anti-aliasing failed"
noaa=$(rms ref.png noaa.png)
[ -n "$noaa" ] || hard_error "idiff gave no RMS error"
echo "no anti-aliasing: RMS error $noaa"

for preset in fast high paper-tri paper-quad; do
	# shellcheck disable=SC2086
	if ! render "$POVRAY_PATCHED" "$preset.log" +I"$scene" $size +FN +O"$preset.png" +A0.3 +AM4 +AP$preset; then
		fail "$preset: render failed"
		continue
	fi
	e=$(rms ref.png "$preset.png")
	if [ -n "$e" ] && awk -v e="$e" -v n="$noaa" 'BEGIN { exit !(e < 0.6 * n) }'; then
		pass "$preset: RMS error $e < 0.6 x $noaa"
	else
		fail "$preset: RMS error '$e' not below 0.6 x $noaa"
	fi
done

finish
