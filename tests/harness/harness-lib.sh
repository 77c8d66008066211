# harness-lib.sh - sourced by the harness tests (POSIX sh).
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
#
# Sets HARNESS (the flipaa-render binary), HARNESS_CACHE (analytic reference
# cache in the build tree), FIELDS (committed dense fields) and a scratch
# directory $work; exits 77 when flipaa-render was not built.
: "${top_builddir:=.}"
: "${top_srcdir:=${srcdir:-.}}"
HARNESS=$top_builddir/tests/harness/flipaa-render
HARNESS_CACHE=$top_builddir/tests/harness/cache
FIELDS=$top_srcdir/tests/data/fields
if [ ! -x "$HARNESS" ]; then
	echo "SKIP: $HARNESS not built (configure found no OpenImageIO)"
	exit 77
fi
mkdir -p "$HARNESS_CACHE" || exit 99
work=$(mktemp -d "${TMPDIR:-/tmp}/flipaa-harness.XXXXXX") || exit 99
trap 'rm -rf "$work"' EXIT INT TERM

# harness ARGS... : run flipaa-render, append its kv rows to $work/rows.
# Exit status 3 (a kernel check failed: bookkeeping, tiling) sets
# kernel_failed=1 and goes on; any other failure is a hard error.
kernel_failed=0
harness()
{
	"$HARNESS" --format kv "$@" >>"$work/rows" 2>"$work/err"
	rc=$?
	cat "$work/err" >&2
	if [ $rc -eq 3 ]; then
		echo "FAIL: kernel check in: flipaa-render $*"
		kernel_failed=1
	elif [ $rc -ne 0 ]; then
		echo "ERROR: flipaa-render $* exited with $rc"
		exit 99
	fi
}

# expect DESCRIPTION AWK-CONDITION VALUE: prints ok or FAIL; a failure sets
# fail=1 (the caller starts with fail=0 and exits with it)
expect()
{
	if awk -v v="$3" "BEGIN { exit !($2) }"; then
		echo "ok   $1 ($3)"
	else
		echo "FAIL $1 ($3)"
		fail=1
	fi
}

# kv_get SOURCE METHOD KEY: a value from $work/rows
kv_get()
{
	awk -v s="source=$1" -v m="method=$2" -v k="$3=" '
	{ hs = hm = 0; v = ""
	  for (i = 1; i <= NF; i++) {
		if ($i == s) hs = 1
		if ($i == m) hm = 1
		if (index($i, k) == 1) v = substr($i, length(k) + 1)
	  }
	  if (hs && hm) { print v; exit } }' "$work/rows"
}

# check_floors: reads "source method psnr_floor rays_ceiling" lines on stdin
# (# comments allowed) and checks every one against $work/rows:
# PSNR >= floor and rays/px <= ceiling.  Exit status 0 if all hold, 1 if
# one fails, 99 if a row is missing.
check_floors()
{
	grep -v '^[[:space:]]*#' | grep -v '^[[:space:]]*$' >"$work/floors"
	awk '
	function val(line, key,   n, i, kv) {
		n = split(line, kv, " ")
		for (i = 1; i <= n; i++)
			if (index(kv[i], key "=") == 1)
				return substr(kv[i], length(key) + 2)
		return ""
	}
	FNR == NR { want[$1 " " $2] = $3 " " $4; order[++nw] = $1 " " $2; next }
	{ got[val($0, "source") " " val($0, "method")] = $0 }
	END {
		bad = 0; missing = 0
		for (k = 1; k <= nw; k++) {
			key = order[k]
			if (!(key in got)) { print "MISSING " key; missing = 1; continue }
			split(want[key], w, " ")
			p = val(got[key], "psnr"); r = val(got[key], "rays") + 0
			ok_p = (p == "inf" || p + 0 >= w[1] + 0)
			ok_r = (r <= w[2] + 0)
			printf "%s %-30s psnr %8s (floor %6.2f)  rays %7.4f (ceiling %7.4f)\n", \
			       (ok_p && ok_r) ? "ok  " : "FAIL", key, p, w[1], r, w[2]
			if (!(ok_p && ok_r)) bad = 1
		}
		exit missing ? 99 : bad
	}' "$work/floors" "$work/rows"
}
