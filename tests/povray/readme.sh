#!/bin/sh
# The README stays true: its commands and its table of options work.
#
# - every "tests/bootstrap-debian.sh && make TARGET" line names an
#   executable script and a target of the generated Makefile;
# - every "build/povray/bin/povray ..." line renders with the patched POV-Ray
#   (on a small scene: +I, +W, +H and +O are replaced);
# - every row of the options table (the block under the header line
#   "option (add to the command) ..." up to its closing rule) renders a small
#   scene with those options added to the first command's (+A0.3 +AM4), and
#   what the options name shows in the
#   render: method 4 in POV-Ray's options and statistics, the preset (+AP,
#   Antialias_Preset=) and threshold mode (+AT) in the statistics, the sample
#   map file (Antialias_Sample_Map=) written, the first-hit signals (+AO,
#   +AX and their INI names) counted in the statistics.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

readme=$top_srcdir/README
[ -f "$readme" ] || hard_error "no README at $readme"
require_patched

scene=$TEST_SCENES/edges.pov

# the two commands at the top
targets=$(sed -n 's/^ *tests\/bootstrap-debian\.sh && make \([a-z-]*\).*/\1/p' "$readme")
[ -n "$targets" ] || fail "README: no 'tests/bootstrap-debian.sh && make TARGET' command"
[ -x "$top_srcdir/tests/bootstrap-debian.sh" ] || fail "README names tests/bootstrap-debian.sh, which is not an executable script"
for t in $targets; do
	if grep -q "^$t:" "$top_builddir/Makefile"; then
		pass "README command: make $t is a target"
	else
		fail "README command: make $t is not a target of $top_builddir/Makefile"
	fi
done

# check_render LOG OPTIONS...: the render succeeded and shows what OPTIONS name
check_render() {
	_log=$1
	shift
	_want_map=
	for _o in "$@"; do
		case "$_o" in
			+AM4 | Sampling_Method=4)
				grep -q "Antialiasing\.*On  *(Method 4" "$_log" ||
					fail "'$*': POV-Ray does not report method 4"
				grep -q "^Adaptive AA (Method 4): " "$_log" ||
					fail "'$*': no method 4 statistics"
				;;
			+AP* | Antialias_Preset=*)
				_p=${_o#+AP}
				_p=${_p#Antialias_Preset=}
				grep -q "^Adaptive AA (Method 4): preset $_p," "$_log" ||
					fail "'$*': statistics do not name preset $_p"
				;;
			+AT* | Antialias_Threshold_Mode=*)
				_m=${_o#+AT}
				_m=${_m#Antialias_Threshold_Mode=}
				grep -q "^Adaptive AA (Method 4): .*threshold ($_m)" "$_log" ||
					fail "'$*': statistics do not name threshold mode $_m"
				;;
			+AO | Antialias_Object_Edges=on)
				grep -q "^Signals:  object edges [0-9]" "$_log" ||
					fail "'$*': statistics do not count the object-edge signal"
				;;
			+AX | Antialias_Texture_Gradient=on)
				grep -q "^Signals:  .*texture-quiet [0-9]" "$_log" ||
					fail "'$*': statistics do not count the texture-aware gradient"
				;;
			Antialias_Sample_Map=*)
				_want_map=${_o#Antialias_Sample_Map=}
				;;
		esac
	done
	if [ -n "$_want_map" ]; then
		[ -s "$_want_map" ] && grep -q "^Sample map: written to " "$_log" ||
			fail "'$*': sample map $_want_map not written"
		rm -f "$_want_map"
	fi
}

# try_row WHAT LOG OPTIONS ARGS...: render ARGS into out.png and check what
# OPTIONS name
try_row() {
	_what=$1
	_rlog=$2
	_opts=$3
	shift 3
	rm -f out.png
	if render "$POVRAY_PATCHED" "$_rlog" "$@" && [ -s out.png ]; then
		_before=$failures
		# shellcheck disable=SC2086
		check_render "$_rlog" $_opts
		[ "$failures" -eq "$_before" ] && pass "$_what"
	else
		fail "$_what: does not render: $(grep -v '^ *$' "$_rlog" | tail -n 2 | tr '\n' ' ')"
	fi
}

# the render commands; the first one's own options (+A0.3 +AM4) are what
# the rows of the options table are added to
n=0
base=
grep '^ *build/povray/bin/povray ' "$readme" >commands.txt
while read -r cmd; do
	n=$((n + 1))
	# shellcheck disable=SC2086
	set -- $cmd
	shift
	args=
	for a in "$@"; do
		case "$a" in
			+I*) a=+I$scene ;;
			+W[0-9]*) a=+W48 ;;
			+H[0-9]*) a=+H36 ;;
			+O*) a=+Oout.png ;;
			-D) ;;
			*) [ "$n" -eq 1 ] && base="$base $a" ;;
		esac
		args="$args $a"
	done
	# shellcheck disable=SC2086
	try_row "README command: povray$args" command$n.log "$args" $args +FN
done <commands.txt
[ "$n" -gt 0 ] || fail "README: no build/povray/bin/povray command"

# the options table: a row's options start in the column of the rule under
# the header and end at two spaces (or the end of the line: a long row has
# its description on the next line); rows with nothing in that column
# continue the description of the row above
awk '
	/^ *option \(add to the command\) / { head = 1; next }
	head == 1 && /^ *-+ / { match($0, /-+/); start = RSTART; head = 2; next }
	head == 2 && /^ *-+ / { exit }
	head == 2 {
		opt = substr($0, start)
		sub(/  .*/, "", opt)
		if (opt != "") print opt
	}
' "$readme" >options.txt
rows=$(wc -l <options.txt)
[ "$rows" -ge 5 ] || fail "README: options table not found or shorter than 5 rows ($rows)"
n=0
while read -r opts; do
	n=$((n + 1))
	# shellcheck disable=SC2086
	try_row "README option: $opts" option$n.log "$opts" +I"$scene" +W48 +H36 +FN +Oout.png +WT2 $base $opts
done <options.txt

finish
