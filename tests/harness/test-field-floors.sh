#!/bin/sh
# Quality floors of dense-field playback on the committed 8x fields
# (tests/data/fields, 80x60 target, rendered by make-fields.sh from Debian's
# POV-Ray examples), for the anchors and the paper presets.  Floor = PSNR
# measured when written minus 0.5 dB, ceiling = measured rays/px plus 2 %.
# Measured with (from the build tree):
#   tests/harness/flipaa-render --field tests/data/fields/NAME-80x60-s8.exr \
#     --scale 8 --format kv --method noaa --method grid10 --method rooks8 \
#     --method paper-tri --method paper-quad
# Regenerate the table with: tests/harness/bench-quality.sh --floors BINARY
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
. "${top_srcdir:-${srcdir:-.}}/tests/harness/harness-lib.sh"

for f in Checkered_plane shadows bwstripe; do
	harness --field "$FIELDS/$f-80x60-s8.exr" --scale 8 \
		--method noaa --method grid10 --method rooks8 \
		--method paper-tri --method paper-quad
done

status=0
check_floors <<'FLOORS' || status=$?
# source method psnr_floor rays_ceiling
Checkered_plane-80x60-s8 noaa           14.66   1.0200
Checkered_plane-80x60-s8 grid10         25.42  10.2000
Checkered_plane-80x60-s8 rooks8         28.08   8.1600
Checkered_plane-80x60-s8 paper-tri      22.31   2.2789
Checkered_plane-80x60-s8 paper-quad     25.40   6.3062
shadows-80x60-s8 noaa           30.71   1.0200
shadows-80x60-s8 grid10         45.02  10.2000
shadows-80x60-s8 rooks8         41.97   8.1600
shadows-80x60-s8 paper-tri      42.20   2.1616
shadows-80x60-s8 paper-quad     47.07   5.9050
bwstripe-80x60-s8 noaa            6.20   1.0200
bwstripe-80x60-s8 grid10         20.58  10.2000
bwstripe-80x60-s8 rooks8         17.85   8.1600
bwstripe-80x60-s8 paper-tri      12.86   4.1064
bwstripe-80x60-s8 paper-quad     16.85  14.4458
FLOORS
[ $status -eq 0 ] && [ $kernel_failed -ne 0 ] && status=1
exit $status
