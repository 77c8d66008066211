#!/bin/sh
# Quality floors of the analytic scenes (80x60) for every preset: they hold
# libflipaa's output (the anchors are the harness's own renders, checked by
# test-harness-selfcheck.sh), and give the shipped presets a floor without
# the patched POV-Ray.  Each floor is the PSNR measured when it was written
# minus 0.5 dB; each rays ceiling is the measured rays/px plus 2 %.
# Measured with (from the build tree; the reference is 64x64 stratified
# samples per pixel):
#   tests/harness/flipaa-render --scene SCENE --size 80x60 --format kv \
#     --cache tests/harness/cache --method paper-tri --method paper-quad \
#     --method fast --method high
# Regenerate the table with: tests/harness/bench-quality.sh --floors BINARY
# (prints the rows below from a fresh run).
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
. "${top_srcdir:-${srcdir:-.}}/tests/harness/harness-lib.sh"

for scene in zoneplate siemens lines checker shadow highlights ramp flat; do
	harness --scene "$scene" --size 80x60 --cache "$HARNESS_CACHE" \
		--method paper-tri --method paper-quad --method fast --method high
done

status=0
check_floors <<'FLOORS' || status=$?
# source method psnr_floor rays_ceiling
zoneplate        paper-tri      20.41   4.2254
zoneplate        paper-quad     26.79  15.4522
zoneplate        fast           21.72   3.6032
zoneplate        high           21.72   3.6032
siemens          paper-tri      24.37   2.6334
siemens          paper-quad     30.88   7.5880
siemens          fast           26.60   3.9228
siemens          high           34.75  12.9507
lines            paper-tri      19.03   2.0061
lines            paper-quad     22.19   5.5582
lines            fast           24.20   6.7403
lines            high           24.33   7.6736
checker          paper-tri      23.91   2.1990
checker          paper-quad     28.30   5.7146
checker          fast           32.70   6.6530
checker          high           33.78   7.5457
shadow           paper-tri      36.77   1.4655
shadow           paper-quad     47.46   2.8008
shadow           fast           49.20   2.5498
shadow           high           49.39   2.8172
highlights       paper-tri      22.31   1.3252
highlights       paper-quad     23.08   2.1718
highlights       fast           22.94   1.4544
highlights       high           22.81   1.4933
ramp             paper-tri      99.00   3.9372
ramp             paper-quad     99.00  15.4148
ramp             fast           99.00   1.3864
ramp             high           99.00   1.4986
flat             paper-tri      99.00   1.3048
flat             paper-quad     99.00   2.0698
flat             fast           99.00   1.3048
flat             high           99.00   1.3048
FLOORS
[ $status -eq 0 ] && [ $kernel_failed -ne 0 ] && status=1
exit $status
