#!/bin/sh
# Quality floors of dense-field playback on the committed 8x fields
# (tests/data/fields, 80x60 target, rendered by make-fields.sh from Debian's
# POV-Ray examples), for every preset: libflipaa's output, so the shipped
# presets have a floor without the patched POV-Ray.  Floor = PSNR measured
# when written minus 0.5 dB, ceiling = measured rays/px plus 2 %.
# Measured with (from the build tree):
#   tests/harness/flipaa-render --field tests/data/fields/NAME-80x60-s8.exr \
#     --scale 8 --format kv --method paper-tri --method paper-quad \
#     --method fast --method high
# Regenerate the table with: tests/harness/bench-quality.sh --floors BINARY
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
. "${top_srcdir:-${srcdir:-.}}/tests/harness/harness-lib.sh"

for f in Checkered_plane shadows bwstripe; do
	harness --field "$FIELDS/$f-80x60-s8.exr" --scale 8 \
		--method paper-tri --method paper-quad --method fast --method high
done

status=0
check_floors <<'FLOORS' || status=$?
# source method psnr_floor rays_ceiling
Checkered_plane-80x60-s8 paper-tri      22.31   2.2789
Checkered_plane-80x60-s8 paper-quad     25.40   6.3062
Checkered_plane-80x60-s8 fast           29.65   5.7256
Checkered_plane-80x60-s8 high           31.70   7.6749
shadows-80x60-s8 paper-tri      42.20   2.1616
shadows-80x60-s8 paper-quad     47.07   5.9050
shadows-80x60-s8 fast           47.18   3.0949
shadows-80x60-s8 high           47.19   4.1761
bwstripe-80x60-s8 paper-tri      12.86   4.1064
bwstripe-80x60-s8 paper-quad     16.85  14.4458
bwstripe-80x60-s8 fast           15.78   5.2216
bwstripe-80x60-s8 high           15.78   5.2216
FLOORS
[ $status -eq 0 ] && [ $kernel_failed -ne 0 ] && status=1
exit $status
