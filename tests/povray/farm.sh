#!/bin/sh
# farm.sh - povray-farm with GNU parallel (4 local job slots): the frame
# stitched from 2, 3 and 7 strips is pixel-identical to the frame-mode
# render on one machine (two scenes, presets fast and high, +WT1 and +WT2);
# the same strips without the hand-off are not; a strip killed in the
# middle of its render is run again, and one that keeps failing is reported
# and leaves no image behind; the frame size is read from an INI file;
# an animation runs frame by frame.
. "$(dirname "$0")/common.sh"

require_patched
require_tool idiff "openimageio-tools"
require_tool oiiotool "openimageio-tools"
require_tool parallel "Debian package parallel"

farm=$(dirname "$POVRAY_PATCHED")/povray-farm
[ -x "$farm" ] || hard_error "povray-farm not found beside $POVRAY_PATCHED (make povray puts it there)"

# the farm runs the strips with POVRAY; the killing wrapper below stands in
# for it in the last two checks
real_povray=$POVRAY_PATCHED
POVRAY=$real_povray
export POVRAY

scene_edges=$TEST_SCENES/edges.pov
scene_wires=$top_srcdir/povray-scenes/own/thin_wires.pov

# one_machine NAME SCENE W H ARGS...: the reference render
one_machine() {
	_n=$1 _s=$2 _w=$3 _h=$4
	shift 4
	render "$real_povray" "$_n.log" +I"$_s" +W"$_w" +H"$_h" +A0.9 +AM4 "$@" +O"$_n.png" ||
		{ fail "$_n: render failed"; cat "$_n.log"; return 1; }
}

# farmed NAME STRIPS SCENE W H ARGS...
farmed() {
	_n=$1 _k=$2 _s=$3 _w=$4 _h=$5
	shift 5
	"$farm" --strips "$_k" --engine parallel --jobs 4 -- +I"$_s" +W"$_w" +H"$_h" +A0.9 +AM4 "$@" +O"$_n.png" \
		>"$_n.log" 2>&1
}

for scene in edges wires; do
	eval "file=\$scene_$scene"
	if [ "$scene" = edges ]; then w=96 h=72; else w=80 h=64; fi
	for preset in fast high; do
		# edges: presets x threads; wires: fast on 2 threads, high on 1
		wts="1 2"
		if [ $scene = wires ]; then
			if [ $preset = fast ]; then wts=2; else wts=1; fi
		fi
		for wt in $wts; do
			ref=$scene-$preset-wt$wt
			one_machine "$ref" "$file" $w $h +AP$preset +WT$wt || continue
			for strips in 2 3 7; do
				out=$ref-farm$strips
				if ! farmed "$out" $strips "$file" $w $h +AP$preset +WT$wt; then
					fail "$out: povray-farm failed"
					cat "$out.log"
					continue
				fi
				if same_pixels "$ref.png" "$out.png"; then
					pass "$scene $preset +WT$wt: $strips strips = one machine"
				else
					fail "$scene $preset +WT$wt: $strips strips differ from one machine"
					idiff "$ref.png" "$out.png" | tail -n 3
				fi
			done
		done
	done
done

# progress per strip, and no work files left after success
out=edges-fast-wt1-farm3
if [ "$(grep -c 'strip [123]/3 .* render done' "$out.log")" = 3 ] &&
   [ "$(grep -c 'strip [123]/3 .* presample done' "$out.log")" = 3 ]; then
	pass "progress: every strip's presample and render reported"
else
	fail "progress lines missing"
	cat "$out.log"
fi
if ls -a | grep -q '^\.povray-farm'; then
	fail "work files left behind after a successful run"
else
	pass "no work files left behind"
fi

# the size from an INI file on the command line, read as POV-Ray reads it:
# options before the first section only, later options win (the +W20
# before the file, the file's Width=40 and +H50 before its later lines)
cat >size.ini <<'EOF'
; the frame size for povray-farm
Width=40 ; overridden by the switch line below
+W96 +H50
Height = 72
[small]
Width=10
Height=10
EOF
if "$farm" --strips 3 --engine parallel --jobs 4 -- +W20 size.ini +I"$scene_edges" +A0.9 +AM4 +APfast +WT1 \
	+Oini.png >ini.log 2>&1 && same_pixels edges-fast-wt1.png ini.png; then
	pass "+W/+H from an INI file: 3 strips = one machine's 96x72"
else
	fail "the size from an INI file (image $(image_size ini.png 2>/dev/null))"
	cat ini.log
fi

# the same strips, each with its own presample (no hand-off), are another
# image: the hand-off is what makes them equal
ref=edges-fast-wt1
render "$real_povray" naive1.log +I"$scene_edges" +W96 +H72 +A0.9 +AM4 +APfast +SR1 +ER24 +Onaive1.png &&
render "$real_povray" naive2.log +I"$scene_edges" +W96 +H72 +A0.9 +AM4 +APfast +SR25 +ER48 +Onaive2.png &&
render "$real_povray" naive3.log +I"$scene_edges" +W96 +H72 +A0.9 +AM4 +APfast +SR49 +ER72 +Onaive3.png &&
	oiiotool naive1.png naive2.png --add naive3.png --add -d uint8 -o naive.png
if [ -f naive.png ] && ! same_pixels "$ref.png" naive.png; then
	pass "three strips without the hand-off differ from one machine (the check can fail)"
else
	fail "strips without the hand-off equal one machine: the scene proves nothing"
fi

# a wrapper that kills the render of the strip holding row 25 (the second
# of three) in the middle: every time, or (with a marker) only the first
cat >killer.sh <<EOF
#!/bin/sh
case " \$* " in
*" +SR25 "*" +O"*)
	if [ ! -e "$scratch/kill-once" ] || [ ! -e "$scratch/killed" ]; then
		: >"$scratch/killed"
		"$real_povray" "\$@" &
		pid=\$!
		sleep 0.3
		kill -9 \$pid
		wait \$pid
		exit \$?
	fi ;;
esac
exec "$real_povray" "\$@"
EOF
chmod +x killer.sh

: >kill-once
rm -f killed
POVRAY=$scratch/killer.sh farmed killed-once 3 "$scene_edges" 96 72 +APfast +WT1
rc=$?
if [ $rc -eq 0 ] && [ -e killed ] && grep -q 'strip 2/3 .* render failed (exit status 137.*retrying once' killed-once.log &&
   same_pixels "$ref.png" killed-once.png; then
	pass "a strip killed mid-render is run again and the image is right"
else
	fail "killed strip not retried (exit $rc)"
	cat killed-once.log
fi

rm -f kill-once killed
POVRAY=$scratch/killer.sh farmed killed-always 3 "$scene_edges" 96 72 +APfast +WT1
rc=$?
if [ $rc -eq 1 ] && grep -q 'strip 2/3 .* render FAILED twice' killed-always.log &&
   grep -q 'FAILED: failed-render-1; no image written' killed-always.log &&
   [ ! -e killed-always.png ] && ! ls -a | grep -q -e '^\.killed-always' -e 'killed-always.*strip-[0-9]'; then
	pass "a strip that keeps failing is reported, exit 1, no image under the +O name"
else
	fail "a failing strip: exit $rc, or an image was left"
	cat killed-always.log
	ls -a
fi

# an animation: each frame one job, under POV-Ray's own frame names
check_farm_animation "$farm" parallel 2 +A0.9 +AM4

# bad input names the problem: refused WHAT PATTERN FARM-ARGS...
refused() {
	_what=$1 _pattern=$2
	shift 2
	if "$farm" "$@" >bad.log 2>&1; then
		fail "$_what accepted"
	elif grep -q -- "$_pattern" bad.log; then
		pass "$_what refused: $(cat bad.log)"
	else
		fail "$_what: unclear message"
		cat bad.log
	fi
}
refused "--strips 0" 'strips 0: must be 1..4096' --strips 0 -- +I"$scene_edges" +W96 +H72 +AM4
refused "no +W/+H" 'no image width: give +W on the command line or Width= in an INI file' \
	--strips 2 -- +I"$scene_edges" +AM4
refused "an INI section that is not there" 'the INI file size.ini has no section \[none\]' \
	--strips 2 -- 'size.ini[none]' +I"$scene_edges" +AM4
refused "40 strips of 72 rows" 'takes 1..36 strips' --strips 40 -- +I"$scene_edges" +W96 +H72 +AM4

finish
