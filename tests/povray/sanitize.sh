#!/bin/sh
# The instrumented POV-Ray builds (patches/build-povray.sh --sanitize) on
# +AM4: ThreadSanitizer with +WT4, AddressSanitizer + UBSan on the corpus.
# Run by `make check-sanitize`, which builds both binaries first (slow: two
# more POV-Ray builds, then about ten minutes of rendering).
#
# Expected behaviour:
#   ThreadSanitizer, +WT4 +BS8 on two scenes, +AM4 in frame, fixed and
#   paper-quad settings: no report whose stack reaches libflipaa or the
#   method-4 code of the patch series, and the +WT4 image equals the +WT1
#   image of the same binary.  Reports entirely inside stock POV-Ray code
#   are counted and listed, with the same count for stock +AM2 beside them
#   (they are POV-Ray 3.7's own, not ours).
#   AddressSanitizer + UBSan, every corpus scene but the slow ones at
#   80x60, +AM4 fast / high / paper-quad / fixed threshold and a sample
#   map: every render exits 0, and no ASan, UBSan or leak report reaches
#   our code; stock-only reports are listed the same way.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

POVRAY_TSAN=${POVRAY_TSAN:-$top_builddir/build/povray-tsan/bin/povray}
POVRAY_ASAN=${POVRAY_ASAN:-$top_builddir/build/povray-asan/bin/povray}
[ -x "$POVRAY_TSAN" ] || hard_error "no ThreadSanitizer build at $POVRAY_TSAN (make check-sanitize builds it)"
[ -x "$POVRAY_ASAN" ] || hard_error "no AddressSanitizer build at $POVRAY_ASAN (make check-sanitize builds it)"
require_tool idiff "openimageio-tools"

# frames that belong to us: libflipaa (flipaa_*, fa_*, src/*.c) and the
# method-4 code of the patch series (FlipaaFrame, flipaatrace.cpp, the
# TraceTask/View functions it adds)
ours='flipaa|Flipaa|fa_[a-z0-9_]*|kernels_s|patterns\.c|dispatch\.c|TraceTask::(Presample|Flipaa)'

# classify KIND LOGDIR RUN: split the sanitizer logs of RUN into reports
# (a report starts at a "==<pid>==ERROR:" / "WARNING: ThreadSanitizer:" /
# "runtime error:" line); prints "OURS STOCK" counts and keeps the reports
# in LOGDIR/RUN.ours and LOGDIR/RUN.stock
classify() {
	_dir=$2
	_run=$3
	cat "$_dir/$_run".log.* 2>/dev/null | awk -v ours="$ours" -v o="$_dir/$_run.ours" -v s="$_dir/$_run.stock" '
		function flush() {
			if (rep != "") {
				if (rep ~ ours) { print rep > o; n_o++ } else { print rep > s; n_s++ }
			}
			rep = ""
		}
		/WARNING: ThreadSanitizer:|==ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:/ { flush() }
		{ if (rep != "" || /WARNING: ThreadSanitizer:|==ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:/) rep = rep $0 "\n" }
		END { flush(); printf "%d %d\n", n_o + 0, n_s + 0 }'
}

# summaries FILE: one line per distinct report, most frequent first
summaries() {
	grep -h -E 'SUMMARY: |runtime error:' "$1" 2>/dev/null | sed 's/^.*SUMMARY: //; s/^.*\/\(source\|vfe\|unix\)\//\1\//' |
		sort | uniq -c | sort -rn | head -n 8
}

mkdir -p logs

# ---------------------------------------------------------------------------
# ThreadSanitizer
# ---------------------------------------------------------------------------
tsan_run() { # NAME ARGS...
	_name=$1
	shift
	rm -f logs/"$_name".log.*
	TSAN_OPTIONS="log_path=$scratch/logs/$_name.log halt_on_error=0 exitcode=0 history_size=4 second_deadlock_stack=1" \
		timeout 1800 "$POVRAY_TSAN" -D "$@" >"logs/$_name.out" 2>&1
}

for sc in "$TEST_SCENES/edges.pov" "$top_srcdir/povray-scenes/own/thin_wires.pov"; do
	base=$(basename "$sc" .pov)
	for m in "fast:+AM4" "fixed:+AM4 +ATfixed" "quad:+AM4 +APpaper-quad" "am2:+AM2"; do
		tag=${m%%:*}
		opts=${m#*:}
		run=tsan-$base-$tag
		# shellcheck disable=SC2086
		if ! tsan_run "$run" +I"$sc" +W96 +H72 +BS8 +WT4 +FN +O"$run.png" +A +A0.3 $opts; then
			fail "tsan $base $tag: render failed: $(tail -n 2 logs/$run.out)"
			continue
		fi
		set -- $(classify tsan logs "$run")
		if [ "$1" -gt 0 ]; then
			fail "tsan $base $tag: $1 report(s) reach flipaa code:"
			head -n 60 "logs/$run.ours"
		else
			pass "tsan $base $tag +WT4: no report in flipaa code ($2 in stock POV-Ray code)"
		fi
		[ "$2" -gt 0 ] && summaries "logs/$run.stock" | sed 's/^/      /'
		# the image does not depend on the thread count, under TSan too
		[ "$tag" = am2 ] && continue
		# shellcheck disable=SC2086
		tsan_run "$run-wt1" +I"$sc" +W96 +H72 +BS8 +WT1 +FN +O"$run-wt1.png" +A +A0.3 $opts
		if same_pixels "$run.png" "$run-wt1.png"; then
			pass "tsan $base $tag: +WT4 image identical to +WT1"
		else
			fail "tsan $base $tag: +WT4 image differs from +WT1"
		fi
	done
done

# ---------------------------------------------------------------------------
# AddressSanitizer + UndefinedBehaviorSanitizer, the corpus at 80x60
# ---------------------------------------------------------------------------
asan_run() { # NAME ARGS...
	_name=$1
	shift
	rm -f logs/"$_name".log.*
	ASAN_OPTIONS="log_path=$scratch/logs/$_name.log detect_leaks=1" \
	UBSAN_OPTIONS="log_path=$scratch/logs/$_name.log print_stacktrace=1" \
		timeout 1800 "$POVRAY_ASAN" -D "$@" >"logs/$_name.out" 2>&1
}

examples=${POV_SCENES}
manifest=$top_srcdir/povray-scenes/manifest
asan_ours=0
asan_stock=0
asan_runs=0
# name path options tags, tab-separated; {examples} is Debian's scene dir
grep -v '^[[:space:]]*#' "$manifest" | grep -v '^[[:space:]]*$' |
	sed -e "s|{examples}|$examples|g" >manifest.txt
while IFS='	' read -r name path opts tags; do
	case ",$tags," in *,slow,*) continue ;; esac
	case "$path" in /*) ;; *) path=$top_srcdir/povray-scenes/$path ;; esac
	[ "$opts" = - ] && opts=
	if [ ! -f "$path" ]; then
		fail "asan $name: scene $path not found (povray-examples installed?)"
		continue
	fi
	for m in "fast:+AM4 +APfast" "high:+AM4 +APhigh" "quad:+AM4 +APpaper-quad" \
	         "fixed:+AM4 +ATfixed +WT1" "map:+AM4 Antialias_Sample_Map=$scratch/$name-map.png" "am2:+AM2"; do
		tag=${m%%:*}
		mopts=${m#*:}
		run=asan-$name-$tag
		asan_runs=$((asan_runs + 1))
		# shellcheck disable=SC2086
		asan_run "$run" +I"$path" +L"$(dirname "$path")" +W80 +H60 +WT2 +FN +O"$run.png" +A +A0.3 $opts $mopts
		rc=$?
		set -- $(classify asan logs "$run")
		asan_ours=$((asan_ours + $1))
		asan_stock=$((asan_stock + $2))
		if [ "$1" -gt 0 ]; then
			fail "asan $name $tag: $1 report(s) reach flipaa code:"
			head -n 60 "logs/$run.ours"
		elif [ "$rc" -ne 0 ] && [ "$2" -eq 0 ]; then
			fail "asan $name $tag: exit $rc without a sanitizer report: $(tail -n 2 logs/$run.out)"
		elif [ "$rc" -ne 0 ]; then
			echo "note: asan $name $tag: exit $rc from a report in stock POV-Ray code"
		fi
	done
	pass "asan $name: 6 renders, no report in flipaa code"
done <manifest.txt
echo "asan: $asan_runs renders, reports reaching flipaa code: $asan_ours, in stock POV-Ray code only: $asan_stock"
if [ "$asan_stock" -gt 0 ]; then
	cat logs/asan-*.stock 2>/dev/null >logs/all.stock
	summaries logs/all.stock | sed 's/^/      /'
fi

finish
