#!/bin/sh
# Quality floors of the analytic scenes (80x60) for the anchors and the
# paper presets.  Each floor is the PSNR measured when it was written minus
# 0.5 dB; each rays ceiling is the measured rays/px plus 2 %.  Measured with
# (from the build tree; the reference is 64x64 stratified samples per pixel):
#   tests/harness/flipaa-render --scene SCENE --size 80x60 --format kv \
#     --cache tests/harness/cache --method noaa --method grid10 \
#     --method rooks8 --method paper-tri --method paper-quad
# Regenerate the table with: tests/harness/bench-quality.sh --floors BINARY
# (prints the rows below from a fresh run).
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
. "${top_srcdir:-${srcdir:-.}}/tests/harness/harness-lib.sh"

for scene in zoneplate siemens lines checker shadow highlights ramp flat; do
	harness --scene "$scene" --size 80x60 --cache "$HARNESS_CACHE" \
		--method noaa --method grid10 --method rooks8 \
		--method paper-tri --method paper-quad
done

status=0
check_floors <<'FLOORS' || status=$?
# source method psnr_floor rays_ceiling
zoneplate        noaa           14.87   1.0200
zoneplate        grid10         33.58  10.2000
zoneplate        rooks8         34.86   8.1600
zoneplate        paper-tri      20.41   4.2254
zoneplate        paper-quad     26.79  15.4522
siemens          noaa           16.66   1.0200
siemens          grid10         30.63  10.2000
siemens          rooks8         29.79   8.1600
siemens          paper-tri      24.37   2.6334
siemens          paper-quad     30.88   7.5880
lines            noaa           16.03   1.0200
lines            grid10         27.18  10.2000
lines            rooks8         27.63   8.1600
lines            paper-tri      19.03   2.0061
lines            paper-quad     22.19   5.5582
checker          noaa           18.33   1.0200
checker          grid10         27.96  10.2000
checker          rooks8         31.56   8.1600
checker          paper-tri      23.91   2.1990
checker          paper-quad     28.30   5.7146
shadow           noaa           30.37   1.0200
shadow           grid10         44.01  10.2000
shadow           rooks8         42.01   8.1600
shadow           paper-tri      36.77   1.4655
shadow           paper-quad     47.46   2.8008
highlights       noaa           20.66   1.0200
highlights       grid10         24.78  10.2000
highlights       rooks8         24.38   8.1600
highlights       paper-tri      22.31   1.3252
highlights       paper-quad     23.08   2.1718
ramp             noaa           99.00   1.0200
ramp             grid10         99.00  10.2000
ramp             rooks8         99.00   8.1600
ramp             paper-tri      99.00   3.9372
ramp             paper-quad     99.00  15.4148
flat             noaa           99.00   1.0200
flat             grid10         99.00  10.2000
flat             rooks8         99.00   8.1600
flat             paper-tri      99.00   1.3048
flat             paper-quad     99.00   2.0698
FLOORS
[ $status -eq 0 ] && [ $kernel_failed -ne 0 ] && status=1
exit $status
