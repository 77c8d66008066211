#!/bin/sh
# SIGINT during each pass of +AM4, then +C (Continue_Trace).
#
# Expected behaviour, for an interrupt during the presample pass (pass 1)
# and during the render pass (pass 2):
#   - POV-Ray stops within seconds (no hang), exits with 2 and says
#     "Render cancelled by user"; it does not crash (no exit > 128);
#   - it writes no output image (POV-Ray 3.7 writes the image only when the
#     render completes), so there is never a truncated or corrupt picture,
#     and it keeps the render state file for +C (OUTPUT.pov-state beside
#     the image, not empty);
#   - the same command with +C finishes (exit 0) and its image has exactly
#     the pixels of an uninterrupted render (frame threshold mode: the
#     presample pass is redone over the whole frame, so the threshold and
#     every decision are the same).
# The pass is read off POV-Ray's progress lines: "Performing AA presample:
# N of M pixels" in the presample pass, "Rendered N of M pixels" in the
# render pass (patches/0007).
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
require_tool idiff "openimageio-tools"
require_tool iinfo "openimageio-tools"

scene=$TEST_SCENES/soft_slow.pov
args="+I$scene +W320 +H240 +WT2 +FN +A +AM4 +A0.3"

# shellcheck disable=SC2086
if ! render "$POVRAY_PATCHED" full.log $args +Ofull.png; then
	hard_error "uninterrupted render failed: $(tail -n 2 full.log)"
fi

# progress LOG: prints "PASS LINES": the pass the last progress line belongs
# to and how many progress lines that pass has shown so far
progress() {
	tr '\r' '\n' <"$1" |
		sed -n -e 's/.*Performing AA presample: \([0-9][0-9]*\) of [0-9][0-9]* pixels.*/1 \1/p' \
			-e 's/.*Rendered \([0-9][0-9]*\) of [0-9][0-9]* pixels.*/2 \1/p' |
		awk 'BEGIN { pass = 1; n = 0 }
		     { if ($1 != pass) { pass = $1; n = 0 } n++ }
		     END { print pass, n }'
}

# interrupt PASS: start the render, send SIGINT once PASS has shown 3
# progress lines, check the exit, then continue with +C
interrupt() {
	_pass=$1
	_out=int$_pass.png
	_state=int$_pass.pov-state
	rm -f "$_out" "$_state" int$_pass.log
	# shellcheck disable=SC2086
	"$POVRAY_PATCHED" -D $args +O"$_out" >int$_pass.log 2>&1 &
	_pid=$!
	_ticks=0
	_sent=no
	while kill -0 "$_pid" 2>/dev/null; do
		set -- $(progress int$_pass.log)
		if [ "$_sent" = no ] && [ "$1" -eq "$_pass" ] && [ "$2" -ge 3 ]; then
			kill -INT "$_pid"
			_sent=yes
			_at="pass $1 after $2 progress lines"
		fi
		_ticks=$((_ticks + 1))
		if [ "$_ticks" -ge 1200 ]; then   # 120 s
			kill -KILL "$_pid" 2>/dev/null
			fail "pass $_pass: povray still running 120 s after start (${_at:-no SIGINT sent}): hang"
			return
		fi
		sleep 0.1
	done
	wait "$_pid"
	_rc=$?
	# a busy machine can make POV-Ray's frontend give up before the render
	# starts (see render() in common.sh): try once more
	if [ "$_sent" = no ] && [ "${_retried:-no}" = no ] &&
	   grep -q "Timed out waiting for worker thread startup" int$_pass.log; then
		echo "note: POV-Ray startup timed out (busy machine), retrying once"
		_retried=yes
		interrupt "$_pass"
		return
	fi
	if [ "$_sent" = no ]; then
		fail "pass $_pass: the render ended (exit $_rc) before pass $_pass showed 3 progress lines"
		return
	fi
	if [ "$_rc" -gt 128 ]; then
		fail "pass $_pass: povray died from signal $((_rc - 128)) after SIGINT at $_at"
	elif [ "$_rc" -ne 2 ]; then
		fail "pass $_pass: exit $_rc after SIGINT at $_at (expected 2, user abort)"
	elif ! grep -q "Render cancelled by user" int$_pass.log; then
		fail "pass $_pass: exit 2 but no 'Render cancelled by user' message"
	else
		pass "pass $_pass: SIGINT at $_at: exit 2, 'Render cancelled by user'"
	fi
	# the interrupt must have landed in the pass it was meant for
	set -- $(progress int$_pass.log)
	if [ "$1" -ne "$_pass" ]; then
		fail "pass $_pass: the last progress line is from pass $1"
	fi
	if [ -e "$_out" ]; then
		fail "pass $_pass: the cancelled render left an image behind ($(iinfo "$_out" 2>&1 | head -n 1))"
	else
		pass "pass $_pass: no output image written for the cancelled render"
	fi
	if [ -s "$_state" ]; then
		pass "pass $_pass: state file $_state kept ($(wc -c <"$_state") bytes)"
	else
		fail "pass $_pass: no state file $_state after the cancelled render (files: $(ls | tr "\n" " "))"
	fi
	# shellcheck disable=SC2086
	if ! render "$POVRAY_PATCHED" cont$_pass.log $args +O"$_out" +C; then
		fail "pass $_pass: +C after the interrupt failed: $(tail -n 2 cont$_pass.log)"
	elif ! same_pixels "$_out" full.png; then
		fail "pass $_pass: +C image differs from the uninterrupted render: $(idiff "$_out" full.png 2>&1 | tail -n 1)"
	else
		pass "pass $_pass: +C finished the render; pixels identical to the uninterrupted render"
	fi
}

_retried=no
interrupt 1
_retried=no
interrupt 2

finish
