#!/bin/sh
# before.sh - build flipaa-bench as it was at an earlier revision, so make
# bench can print the figures before a change next to the current ones,
# measured in the same run.
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
#
#   before.sh SRCDIR REV OUT
#
# Takes src/ and tests/bench/ of REV from SRCDIR's git history and compiles
# the library's files as src/local.am lists them (the ISA kernels with their
# flags) with the bench into OUT.  Exits 77 with a note when SRCDIR is not a
# git clone or does not have REV (a release tarball).
set -eu
srcdir=$1
rev=$2
out=$3
if ! git -C "$srcdir" rev-parse -q --verify "$rev^{commit}" >/dev/null 2>&1; then
	echo "before: no revision $rev in $srcdir (not a git clone?): no figures before the change"
	exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/flipaa-before.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
git -C "$srcdir" archive "$rev" src tests/bench | tar -x -C "$tmp"
portable=$(sed -n '/^FLIPAA_PORTABLE_SOURCES *=/,/[^\\]$/s|.*src/\([a-z_0-9]*\)\.c.*|\1|p' "$tmp/src/local.am")
[ -n "$portable" ] || { echo "before: no FLIPAA_PORTABLE_SOURCES in $rev's src/local.am" >&2; exit 1; }
cflags="-O2 -std=c11 -ffp-contract=off -fno-fast-math -DFLIPAA_HAVE_X86=1 -D_POSIX_C_SOURCE=200809L -I$tmp/src"
objs=
for f in $portable kernels_sse2 kernels_sse41 kernels_avx2; do
	[ -f "$tmp/src/$f.c" ] || continue
	case $f in
		kernels_sse2) isa=-msse2 ;;
		kernels_sse41) isa=-msse4.1 ;;
		kernels_avx2) isa=-mavx2 ;;
		*) isa= ;;
	esac
	# shellcheck disable=SC2086
	${CC:-cc} $cflags $isa -c "$tmp/src/$f.c" -o "$tmp/$f.o"
	objs="$objs $tmp/$f.o"
done
# shellcheck disable=SC2086
${CC:-cc} $cflags "$tmp/tests/bench/flipaa-bench.c" $objs -lm -o "$out"
