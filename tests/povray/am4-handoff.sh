#!/bin/sh
# am4-handoff.sh - the exact threshold hand-off between pieces of a frame
# (Antialias_Presample_Stats, Antialias_Presample_Only,
# Antialias_Threshold_Stats, flipaa-stats merge): halves and 3 and 7 strips
# rendered with the merged statistics of all strips, stitched, are the
# frame-mode render of the whole frame pixel for pixel, and use its
# threshold; without the hand-off they are not.  Damaged, mismatched and
# incomplete statistics, and option combinations that cannot work, stop
# the render with a message that names the problem.
. "$(dirname "$0")/common.sh"

require_patched
require_tool idiff "openimageio-tools"
require_tool oiiotool "openimageio-tools"

stats_tool=$(dirname "$POVRAY_PATCHED")/flipaa-stats
[ -x "$stats_tool" ] || hard_error "flipaa-stats not found beside $POVRAY_PATCHED (make povray puts it there)"

scene=$TEST_SCENES/edges.pov
W=96
H=72
base="+I$scene +W$W +H$H +A0.9 +AM4"

am4() { # NAME ARGS...
	_n=$1
	shift
	# shellcheck disable=SC2086
	render "$POVRAY_PATCHED" "$_n.log" $base "$@" +O"$_n.png"
}

threshold_of() { # LOG: the threshold line of the statistics
	sed -n 's/.*threshold ([a-z]*) \([0-9.]*\).*/\1/p' "$1" | head -n 1
}

# split NAME ARGS... with strips given as "first-last" rows in $rows:
# presample every strip, merge, render every strip with the merged file,
# stitch into NAME.png; with samples=yes the renders read the presample's
# samples instead of tracing them again
samples=no
split() {
	_n=$1
	shift
	# shellcheck disable=SC2046 # _keep gives one word or none
	_keep() { [ "$samples" = yes ] && echo "Antialias_Presample_Samples=$_n-$1.samples"; }
	_files=
	_i=0
	for _r in $rows; do
		_i=$((_i + 1))
		# shellcheck disable=SC2086
		render "$POVRAY_PATCHED" "$_n-pre$_i.log" $base "$@" +SR"${_r%-*}" +ER"${_r#*-}" -F \
			Antialias_Presample_Stats="$_n-$_i.stats" Antialias_Presample_Only=on $(_keep $_i) ||
			{ fail "$_n: presample of rows $_r failed"; cat "$_n-pre$_i.log"; return 1; }
		_files="$_files $_n-$_i.stats"
	done
	# shellcheck disable=SC2086
	"$stats_tool" merge -o "$_n.stats" $_files || { fail "$_n: flipaa-stats merge failed"; return 1; }
	_i=0
	_stack=
	for _r in $rows; do
		_i=$((_i + 1))
		# shellcheck disable=SC2086
		render "$POVRAY_PATCHED" "$_n-$_i.log" $base "$@" +SR"${_r%-*}" +ER"${_r#*-}" \
			Antialias_Threshold_Stats="$_n.stats" $(_keep $_i) +O"$_n-$_i.png" ||
			{ fail "$_n: render of rows $_r failed"; cat "$_n-$_i.log"; return 1; }
		if [ -z "$_stack" ]; then _stack="$_n-$_i.png"; else _stack="$_stack $_n-$_i.png --add"; fi
	done
	# shellcheck disable=SC2086
	oiiotool $_stack -d uint8 -o "$_n.png"
}

for preset in fast high; do
	# fast on 1 and 2 threads, high on 2 (farm.sh has the whole matrix)
	wts="1 2"
	[ $preset = high ] && wts=2
	for wt in $wts; do
		ref=full-$preset-$wt
		am4 "$ref" +AP$preset +WT$wt || { fail "$ref: render failed"; cat "$ref.log"; continue; }
		tref=$(threshold_of "$ref.log")
		for rows in "1-36 37-72" "1-24 25-48 49-72" "1-10 11-20 21-30 31-40 41-50 51-62 63-72"; do
			n=$(echo "$rows" | wc -w)
			out=split-$preset-$wt-$n
			split "$out" +AP$preset +WT$wt || continue
			if same_pixels "$ref.png" "$out.png"; then
				pass "$preset +WT$wt: $n strips with the merged statistics = the whole frame"
			else
				fail "$preset +WT$wt: $n strips with the merged statistics differ from the whole frame"
			fi
			t=$(threshold_of "$out-1.log")
			if [ -n "$t" ] && [ "$t" = "$tref" ]; then
				pass "$preset +WT$wt: $n strips: threshold $t as the whole frame"
			else
				fail "$preset +WT$wt: $n strips: threshold '$t', whole frame '$tref'"
			fi
		done
	done
done

# the strips alone (own presample) have other thresholds: the check means something
rows="1-24 25-48 49-72"
am4 alone1 +APfast +SR1 +ER24 && am4 alone2 +APfast +SR25 +ER48
t1=$(threshold_of alone1.log)
t2=$(threshold_of alone2.log)
tref=$(threshold_of full-fast-1.log)
if [ -n "$t1" ] && { [ "$t1" != "$tref" ] || [ "$t2" != "$tref" ]; }; then
	pass "strips alone get other thresholds ($t1, $t2; whole frame $tref)"
else
	fail "strips alone get the whole frame's threshold ($t1, $t2, $tref): the scene proves nothing"
fi

# rays: the presample-only run traces the primary rays; the render traces
# them again (its own presample checks the file) unless it reads the
# presample's samples, then it traces none
pixels_of() { sed -n 's/^ *Pixels: *\([0-9]*\).*/\1/p' "$1" | head -n 1; }
pre=$(pixels_of split-fast-1-3-pre2.log)
ren=$(pixels_of split-fast-1-3-2.log)
if [ -n "$pre" ] && [ -n "$ren" ] && [ "$pre" = "$ren" ]; then
	pass "without samples files the render traces the strip's $pre primary rays again ($ren)"
else
	fail "primary rays: presample-only '$pre', render '$ren'"
fi
rows="1-24 25-48 49-72"
for preset in fast high; do
	samples=yes
	split kept-$preset +AP$preset +WT2 || continue
	samples=no
	ren=$(pixels_of kept-$preset-2.log)
	if same_pixels full-$preset-2.png kept-$preset.png && [ "$ren" = 0 ]; then
		pass "$preset: 3 strips reading the presample's samples = the whole frame, no primary ray traced twice"
	else
		fail "$preset: with samples files: image differs or render traced '$ren' primary rays"
	fi
done

# refusals: each stops the render (nonzero exit) with its message
refused() { # WHAT PATTERN ARGS...
	_what=$1
	_pat=$2
	shift 2
	# shellcheck disable=SC2086
	if render "$POVRAY_PATCHED" refused.log $base "$@" +Orefused.png; then
		fail "$_what: rendered (exit 0)"
	# POV-Ray wraps long messages: look at them joined into one line
	elif tr -s '\n ' '  ' <refused.log | grep -q -- "$_pat"; then
		pass "$_what: refused ($(tr -s '\n ' '  ' <refused.log | grep -o -- "$_pat.*" | cut -c1-100))"
	else
		fail "$_what: no message matching '$_pat'"
		tail -n 5 refused.log
	fi
}
refused "samples of another strip" "expects 'window 0 24 96 48'" +APfast +SR25 +ER48 \
	Antialias_Threshold_Stats=kept-fast.stats Antialias_Presample_Samples=kept-fast-1.samples
all=split-fast-1-3.stats
refused "another preset" "threshold floor" +APhigh +SR1 +ER24 Antialias_Threshold_Stats=$all
refused "another +A" "threshold cap" +APfast +A0.2 +SR1 +ER24 Antialias_Threshold_Stats=$all
refused "another gamma" "detection gamma" +APfast +AG2.2 +SR1 +ER24 Antialias_Threshold_Stats=$all
refused "another image size" "image size" +APfast +H80 +SR1 +ER24 Antialias_Threshold_Stats=$all
refused "another frame (clock)" "another scene or frame" +APfast +K0.5 +SR1 +ER24 Antialias_Threshold_Stats=$all
"$stats_tool" merge -o two.stats split-fast-1-3-1.stats split-fast-1-3-2.stats
refused "a strip missing" "not all of this render's window" +APfast +SR49 +ER72 Antialias_Threshold_Stats=two.stats
refused "a strip starting on an odd row" "cuts 2x2 pixel blocks" +APfast +SR2 +ER24 Antialias_Threshold_Stats=$all
sed 's/^window 0 24 96 48 /window 0 24 96 48 1/' $all >digit.stats
refused "a changed digit" "check sum does not match" +APfast +SR1 +ER24 Antialias_Threshold_Stats=digit.stats
head -c 100 $all >short.stats
refused "a file cut short" "presample statistics file" +APfast +SR1 +ER24 Antialias_Threshold_Stats=short.stats
refused "no such file" "cannot open presample statistics file" +APfast Antialias_Threshold_Stats=none.stats
refused "an unwritable file" "cannot write" +APfast -F Antialias_Presample_Stats=/nonexistent-dir/x.stats Antialias_Presample_Only=on
refused "presample only with an output file" "add -F" +APfast Antialias_Presample_Stats=x.stats Antialias_Presample_Only=on
refused "presample only without a file" "needs Antialias_Presample_Stats" +APfast -F Antialias_Presample_Only=on
refused "statistics with the fixed threshold" "need Antialias_Threshold_Mode=frame" +APfast +ATfixed Antialias_Threshold_Stats=$all
# another scene (another sky, which rows 1-24 show): under another file
# name the tag tells, under the same name the render's own presample does
sed 's/color rgb <0.6, 0.7, 1>/color rgb <0.6, 0.7, 0.9>/' "$scene" >other.pov
cmp -s "$scene" other.pov && hard_error "other.pov is edges.pov: the sed did not match"
refused "a file of another scene" "another scene or frame" +Iother.pov +APfast +SR1 +ER24 Antialias_Threshold_Stats=$all
cp other.pov edges.pov
refused "another scene under the same file name" "this render measured" +Iedges.pov +APfast +SR1 +ER24 \
	Antialias_Threshold_Stats=$all
# stock methods do not take the options
if render "$POVRAY_PATCHED" refused.log +I"$scene" +W$W +H$H +A0.9 +AM2 Antialias_Threshold_Stats=$all +Orefused.png; then
	fail "+AM2 with Antialias_Threshold_Stats rendered"
elif grep -q "need Sampling_Method 4" refused.log; then
	pass "+AM2 with the statistics options: refused"
else
	fail "+AM2 with the statistics options: unclear message"
	tail -n 5 refused.log
fi

finish
