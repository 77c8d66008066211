#!/bin/sh
# bench-quality.sh - the harness's quality tables.
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
#
# usage: bench-quality.sh BINARY SRCDIR FIELDDIR
#        bench-quality.sh --floors BINARY SRCDIR
#
# The first form prints, for the anchors and every preset: the analytic
# scenes at 160x120 (and 80x60, the size the tests use), the committed 8x
# fields, and 16x fields rendered into FIELDDIR by make-fields.sh (skipped
# without POV-Ray).  The second form reruns exactly what
# test-analytic-floors.sh and test-field-floors.sh measure and prints their
# floor tables (floor = measured PSNR - 0.5 dB, rounded down to 0.01;
# ceiling = measured rays/px + 2 %, rounded up to 0.0001).
# Environment: HARNESS_CACHE (reference cache, default tests/harness/cache),
# THREADS (default 2), FIELD_SCALE (16), FIELD_SIZE ("80 60").
set -u
floors=no
if [ "${1:-}" = "--floors" ]; then
	floors=yes
	shift
fi
if [ $# -lt 2 ]; then
	echo "usage: $0 [--floors] BINARY SRCDIR [FIELDDIR]" >&2
	exit 2
fi
bin=$1 srcdir=$2 fielddir=${3:-tests/harness/fields}
cache=${HARNESS_CACHE:-tests/harness/cache}
threads=${THREADS:-2}
fscale=${FIELD_SCALE:-16}
fsize=${FIELD_SIZE:-80 60}
fields=$srcdir/tests/data/fields
scenes="zoneplate siemens lines checker shadow highlights ramp flat"
committed="Checkered_plane shadows bwstripe"
# the floors hold libflipaa's output: every preset (the anchors are the
# harness's own renders, checked by test-harness-selfcheck.sh)
floor_methods="--method paper-tri --method paper-quad --method fast --method high"
mkdir -p "$cache" || exit 1

if [ $floors = yes ]; then
	to_floors()
	{
		awk '{
			for (i = 1; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
			if (v["psnr"] == "inf") f = 99; else f = int((v["psnr"] - 0.5) * 100) / 100
			c = v["rays"] * 1.02; c = int(c * 10000 + 0.9999) / 10000
			printf "%-16s %-12s %7.2f %8.4f\n", v["source"], v["method"], f, c
		}'
	}
	echo "# analytic (test-analytic-floors.sh)"
	for s in $scenes; do
		"$bin" --scene "$s" --size 80x60 --cache "$cache" --format kv $floor_methods | to_floors
	done
	echo "# fields (test-field-floors.sh)"
	for f in $committed; do
		"$bin" --field "$fields/$f-80x60-s8.exr" --scale 8 --format kv $floor_methods | to_floors
	done
	exit 0
fi

echo "== analytic scenes, 160x120, reference 64x64 stratified samples/px =="
first=yes
for s in $scenes; do
	if [ $first = yes ]; then hdr=; first=no; else hdr=--no-header; fi
	"$bin" --scene "$s" --size 160x120 --cache "$cache" --threads "$threads" --all $hdr || exit 1
done
echo
echo "== committed 8x fields (tests/data/fields), 80x60 =="
first=yes
for f in $committed; do
	if [ $first = yes ]; then hdr=; first=no; else hdr=--no-header; fi
	"$bin" --field "$fields/$f-80x60-s8.exr" --scale 8 --threads "$threads" --all $hdr || exit 1
done
echo
# shellcheck disable=SC2086
if sh "$srcdir/tests/harness/make-fields.sh" "$fielddir" "$fscale" $fsize >/dev/null; then
	set -- $fsize
	echo "== ${fscale}x fields ($fielddir), $1x$2 =="
	first=yes
	for f in $committed; do
		if [ $first = yes ]; then hdr=; first=no; else hdr=--no-header; fi
		"$bin" --field "$fielddir/$f-$1x$2-s$fscale.exr" --scale "$fscale" \
			--threads "$threads" --all $hdr || exit 1
	done
else
	echo "== ${fscale}x fields: not rendered (POV-Ray or its examples missing) =="
fi
