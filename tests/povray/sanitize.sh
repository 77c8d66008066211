#!/bin/sh
# The instrumented POV-Ray builds (patches/build-povray.sh --sanitize) on
# +AM4: ThreadSanitizer with +WT4, AddressSanitizer + UBSan on the corpus.
# Run by `make check-sanitize`, which builds both binaries first (slow: two
# more POV-Ray builds, then 10-15 minutes of rendering on 2 cores).
#
# Expected behaviour:
#   ThreadSanitizer, +WT4 +BS8 on two scenes, +AM4 in frame, fixed and
#   paper-quad settings: no report about libflipaa or the method-4 code of
#   the patch series (see classify below), and the +WT4 image equals the
#   +WT1 image of the same binary.  POV-Ray 3.7 itself has data races
#   (block bookkeeping in ViewData, POVMS messaging, task teardown): those
#   reports are counted and summarised, with stock +AM2 beside them.
#   AddressSanitizer + UBSan, every corpus scene but the slow ones at
#   80x60, +AM4 fast / high / paper-quad / fixed threshold and a sample
#   map: every render writes its 80x60 image and exits 0 or with a report
#   about stock code only (POV-Ray 3.7 leaks about 1 KB in its option
#   parsing, which LeakSanitizer reports at every exit), and no ASan, UBSan
#   or leak report is about our code; the stock reports are summarised.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

POVRAY_TSAN=${POVRAY_TSAN:-$top_builddir/build/povray-tsan/bin/povray}
POVRAY_ASAN=${POVRAY_ASAN:-$top_builddir/build/povray-asan/bin/povray}
[ -x "$POVRAY_TSAN" ] || hard_error "no ThreadSanitizer build at $POVRAY_TSAN (make check-sanitize builds it)"
[ -x "$POVRAY_ASAN" ] || hard_error "no AddressSanitizer build at $POVRAY_ASAN (make check-sanitize builds it)"
require_tool idiff "openimageio-tools"

# frames that belong to us: libflipaa (src/*.c) and the method-4 code of
# the patch series (flipaatrace.cpp, FlipaaFrame/FlipaaTracer, the
# TraceTask/View functions named Flipaa*)
ours='flipaa\.c|patterns\.c|kernels_s[a-z0-9]*\.c|dispatch\.c|flipaatrace|Flipaa'
# frames of the sanitizer runtimes and libc interceptors, skipped when
# looking for the frame a report is about
runtime='libsanitizer|libtsan|libasan|libubsan|libc\.so|interceptors|operator new|operator delete| malloc | free | memcpy | memset | memmove '

# classify LOGDIR RUN: split the sanitizer logs of RUN into reports (one
# starts at a "WARNING: ThreadSanitizer:", "==<pid>==ERROR:" or UBSan
# "runtime error:" line) and print "OURS STOCK VIA": a report is OURS when
# the code it is about is ours: the first non-runtime frame of an access
# stack (TSan: the stacks under "... of size N"; ASan/LSan: the first
# stack), or of the allocation of the memory involved, or the source file
# of a UBSan report.  VIA counts the STOCK reports whose stacks pass
# through our code deeper down (stock POV-Ray code called by method 4, as
# the stock methods call it).  Reports go to LOGDIR/RUN.ours / RUN.stock.
classify() {
	_dir=$1
	_run=$2
	: >"$_dir/$_run.ours"
	: >"$_dir/$_run.stock"
	: >"$_dir/$_run.via"
	cat "$_dir/$_run".log.* 2>/dev/null | awk -v ours="$ours" -v rt="$runtime" \
		-v o="$_dir/$_run.ours" -v s="$_dir/$_run.stock" -v v="$_dir/$_run.via" '
		function flush() {
			if (rep != "") {
				if (mine) { printf "%s", rep > o; n_o++ }
				else { printf "%s", rep > s; n_s++; if (via) { n_v++; printf "%s", rep > v } }
			}
			rep = ""; mine = 0; via = 0; look = 0; stacks = 0
		}
		/WARNING: ThreadSanitizer:|==ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:/ {
			flush()
			tsan = ($0 ~ /ThreadSanitizer/)
			if ($0 ~ /runtime error:/ && $0 ~ ours) mine = 1
		}
		rep == "" && !/WARNING: ThreadSanitizer:|==ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:/ { next }
		{ rep = rep $0 "\n" }
		# a stack we judge by: TSan access and allocation stacks, the first
		# stack of an ASan/LSan report (and its allocation stacks)
		/ of size [0-9]+ at |heap block of size|allocated by thread|Direct leak|Indirect leak/ { look = 1; next }
		/^ *#0 / { stacks++; if (!tsan && stacks == 1) look = 1 }
		/^ *#[0-9]+ / {
			if ($0 ~ ours) via = 1
			if (look && $0 !~ rt) { if ($0 ~ ours) mine = 1; look = 0 }
			next
		}
		/^$/ { look = 0 }
		END { flush(); printf "%d %d %d\n", n_o + 0, n_s + 0, n_v + 0 }'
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
		set -- $(classify logs "$run")
		if [ "$1" -gt 0 ]; then
			fail "tsan $base $tag: $1 report(s) about our code:"
			head -n 60 "logs/$run.ours"
		else
			pass "tsan $base $tag +WT4: no report about our code ($2 about stock POV-Ray code, $3 of them reached through method 4)"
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

# the stock code that method 4 reaches: each distinct report summary, and
# whether the stock +AM2 runs report the same place
grep -h 'SUMMARY:' logs/tsan-*-am2.stock 2>/dev/null | sort -u >am2-summaries.txt
echo "TSan reports about stock code reached through method 4, by place (am2 = also reported under stock +AM2):"
cat logs/tsan-*.via 2>/dev/null | grep 'SUMMARY:' | sort | uniq -c | sort -rn |
	while read -r n line; do
		if grep -qxF "$line" am2-summaries.txt; then also=am2; else also=--; fi
		echo "      $n $also ${line#SUMMARY: ThreadSanitizer: }"
	done | cut -c1-160

# ---------------------------------------------------------------------------
# AddressSanitizer + UndefinedBehaviorSanitizer, the corpus at 80x60
# ---------------------------------------------------------------------------
asan_run() { # NAME ARGS...
	_name=$1
	shift
	rm -f logs/"$_name".log.*
	# new_delete_type_mismatch=0: stock POV-Ray 3.7 deletes its shell-out
	# handler through the base class (vfe.cpp, ~VirtualFrontEnd), which
	# ASan would report and abort on at every exit, before the leak check
	ASAN_OPTIONS="log_path=$scratch/logs/$_name.log detect_leaks=1 new_delete_type_mismatch=0" \
	UBSAN_OPTIONS="log_path=$scratch/logs/$_name.log print_stacktrace=1" \
		timeout 1800 "$POVRAY_ASAN" -D "$@" >"logs/$_name.out" 2>&1
}

examples=${POVRAY_EXAMPLES}
manifest=$top_srcdir/povray-scenes/manifest
asan_ours=0
asan_stock=0
asan_runs=0
asan_stock_exit=0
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
	scene_failures=$failures
	for m in "fast:+AM4 +APfast" "high:+AM4 +APhigh" "quad:+AM4 +APpaper-quad" \
	         "fixed:+AM4 +ATfixed +WT1" "map:+AM4 Antialias_Sample_Map=$scratch/$name-map.png" "am2:+AM2"; do
		tag=${m%%:*}
		mopts=${m#*:}
		run=asan-$name-$tag
		asan_runs=$((asan_runs + 1))
		# shellcheck disable=SC2086
		asan_run "$run" +I"$path" +L"$(dirname "$path")" +W80 +H60 +WT2 +FN +O"$run.png" +A +A0.3 $opts $mopts
		rc=$?
		set -- $(classify logs "$run")
		asan_ours=$((asan_ours + $1))
		asan_stock=$((asan_stock + $2))
		if [ "$1" -gt 0 ]; then
			fail "asan $name $tag: $1 report(s) about our code:"
			head -n 60 "logs/$run.ours"
		elif [ "$(image_size "$run.png")" != "80 60" ]; then
			fail "asan $name $tag: no 80x60 image (exit $rc): $(tail -n 2 logs/$run.out)"
		elif [ "$rc" -ne 0 ] && [ "$2" -eq 0 ]; then
			fail "asan $name $tag: exit $rc without a sanitizer report: $(tail -n 2 logs/$run.out)"
		elif [ "$rc" -ne 0 ]; then
			asan_stock_exit=$((asan_stock_exit + 1))
		fi
	done
	[ "$failures" -eq "$scene_failures" ] && pass "asan $name: 6 renders, no report about our code"
done <manifest.txt
echo "asan: $asan_runs renders; reports about our code: $asan_ours, about stock POV-Ray code: $asan_stock"
echo "      ($asan_stock_exit renders exited nonzero because of a stock report, e.g. LeakSanitizer on POV-Ray's option parsing)"
if [ "$asan_stock" -gt 0 ]; then
	cat logs/asan-*.stock 2>/dev/null >logs/all.stock
	summaries logs/all.stock | sed 's/^/      /'
fi

finish
