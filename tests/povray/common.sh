# common.sh - sourced by the tests in tests/povray/.
#
# Exit codes (automake): 0 pass, 1 fail, 77 skip, 99 hard error.
# A test skips when the patched POV-Ray has not been built (make povray),
# unless FLIPAA_REQUIRE_POVRAY=1, which turns that skip into a hard error.
# Missing comparison tools (idiff, Debian's povray) always skip.
#
# Every render runs in a scratch directory with its own INI file (POVINI),
# so no ./povray.ini or user INI file changes the result.

set -u

: "${top_srcdir:=$(cd "$(dirname "$0")/../.." && pwd)}"
: "${top_builddir:=$top_srcdir}"

# the tests run in a scratch directory: make every path absolute first
top_srcdir=$(cd "$top_srcdir" && pwd)
top_builddir=$(cd "$top_builddir" && pwd)
POVRAY_PATCHED=${POVRAY_PATCHED:-$top_builddir/build/povray/bin/povray}
case "$POVRAY_PATCHED" in
	/*) ;;
	*) POVRAY_PATCHED=$PWD/$POVRAY_PATCHED ;;
esac
POVRAY_STOCK=${POVRAY_STOCK:-/usr/bin/povray}
POVRAY_INCLUDE=${POVRAY_INCLUDE:-/usr/share/povray-3.7/include}
POVRAY_EXAMPLES=${POVRAY_EXAMPLES:-/usr/share/povray-3.7/scenes}
TEST_SCENES=$(cd "$top_srcdir/tests/povray/scenes" && pwd)

test_name=$(basename "$0" .sh)
failures=0

skip() {
	echo "SKIP: $test_name: $*"
	exit 77
}

hard_error() {
	echo "ERROR: $test_name: $*"
	exit 99
}

fail() {
	echo "FAIL: $*"
	failures=$((failures + 1))
}

pass() {
	echo "ok: $*"
}

require_patched() {
	if [ ! -x "$POVRAY_PATCHED" ]; then
		if [ "${FLIPAA_REQUIRE_POVRAY:-}" = 1 ]; then
			hard_error "patched POV-Ray not found at $POVRAY_PATCHED (make povray)"
		fi
		skip "patched POV-Ray not built (make povray)"
	fi
}

require_tool() {
	command -v "$1" >/dev/null 2>&1 || skip "$1 not installed${2:+ ($2)}"
}

require_debian_povray() {
	[ -x "$POVRAY_STOCK" ] || skip "Debian's povray not installed at $POVRAY_STOCK"
}

# scratch directory, removed on exit
scratch=$(mktemp -d "${TMPDIR:-/tmp}/flipaa-povray-test.XXXXXX") || hard_error "mktemp failed"
trap 'rm -rf "$scratch"' EXIT
cd "$scratch" || hard_error "cannot cd to $scratch"
printf 'Library_Path=%s\n' "$POVRAY_INCLUDE" >"$scratch/test.ini"
POVINI=$scratch/test.ini
export POVINI

# render BINARY LOG ARGS...: run POV-Ray headless; returns its exit status
render() {
	_bin=$1
	_log=$2
	shift 2
	"$_bin" -D "$@" >"$_log" 2>&1
	_rc=$?
	# POV-Ray's frontend gives up if its worker thread is slow to start,
	# which happens on a busy machine; that is not what is tested here
	if [ "$_rc" -ne 0 ] && grep -q "Timed out waiting for worker thread startup" "$_log"; then
		echo "note: POV-Ray startup timed out (busy machine), retrying once"
		"$_bin" -D "$@" >"$_log" 2>&1
		_rc=$?
	fi
	return "$_rc"
}

# same_pixels A B: exit 0 if the two images have identical pixels
same_pixels() {
	idiff -q -fail 0 -warn 0 "$1" "$2" >/dev/null 2>&1
}

# image_size FILE: prints "W H"
image_size() {
	iinfo "$1" 2>/dev/null | sed -n 's/.*[^0-9]\([0-9][0-9]*\) *x *\([0-9][0-9]*\),.*/\1 \2/p' | head -n 1
}

# check_farm_animation FARM ENGINE FRAMES ARGS...: an animation (the edges
# scene turning with the clock, 64x48, frames 1..FRAMES, at most 9) through
# FARM --engine ENGINE, frames as independent jobs, equals the frames one
# machine renders (and its first and last frame differ, so the clock moved)
check_farm_animation() {
	_farm=$1 _engine=$2 _frames=$3
	shift 3
	sed 's/rotate y \* 33/rotate y * (33 + 40 * clock)/' "$TEST_SCENES/edges.pov" >anim.pov
	render "$POVRAY_PATCHED" anim-one.log +Ianim.pov +W64 +H48 "$@" +KFI1 +KFF"$_frames" +Oanim-one.png ||
		{ fail "one-machine animation failed"; tail -n 5 anim-one.log; return; }
	"$_farm" --strips 1 --engine "$_engine" --jobs 2 -- +Ianim.pov +W64 +H48 "$@" +KFI1 +KFF"$_frames" \
		+Oanim-farm.png >anim-farm.log 2>&1
	_rc=$?
	_same=yes
	for _f in $(seq 1 "$_frames"); do
		same_pixels anim-one"$_f".png anim-farm"$_f".png || _same=no
	done
	if [ "$_rc" = 0 ] && [ "$_same" = yes ] && [ "$(grep -c 'frame [0-9]* done' anim-farm.log)" = "$_frames" ] &&
	   ! same_pixels anim-farm1.png anim-farm"$_frames".png; then
		pass "$_engine animation: $_frames frames as independent jobs = one machine's frames"
	else
		fail "$_engine animation through povray-farm (exit $_rc)"
		cat anim-farm.log
		ls
	fi
}

finish() {
	if [ "$failures" -gt 0 ]; then
		echo "$test_name: $failures failure(s)"
		exit 1
	fi
	exit 0
}
