#!/bin/sh
# Checks of the stock rows of the harness (stock.cpp: POV-Ray's +AM1 and
# +AM2 played on a source) and of playback-speedup, which reads kernel rows
# against them:
# - a flat scene: the adaptive settings exact; +AM2 traces the (W+1)(H+1)
#   corners and nothing else, +AM1 one centre per pixel;
# - uniform settings (+A0.0) trace their whole pattern: +AM1 +R3 10 rays a
#   pixel, +AM2 +R1/+R2/+R3 the corners and 0/5/21 more per pixel;
# - adaptive settings trace between the two and gain over no refinement;
# - bad stock names are refused with the valid range;
# - playback-speedup finds all seven settings of corpus-report by name,
#   reads a row as good as noaa as at most stock's left end, and refuses
#   input without rows.
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
. "${top_srcdir:-${srcdir:-.}}/tests/harness/harness-lib.sh"

fail=0

# 40x30: (W+1)(H+1) = 1271 corners over 1200 pixels
harness --scene flat --size 40x30 --cache "$HARNESS_CACHE" --stock
for m in am1-default am1-a0.1 am2-default am2-a0.1; do
	expect "flat $m exact" 'v == "inf"' "$(kv_get flat $m psnr)"
done
expect "flat am2-default: corners only" 'v == "1.0592"' "$(kv_get flat am2-default rays)"
expect "flat am1-default: centres only" 'v == "1.0000"' "$(kv_get flat am1-default rays)"

harness --scene checker --size 40x30 --cache "$HARNESS_CACHE" --stock \
	--method am2-uniform-r1 --method noaa
expect "checker am1-uniform-r3: 10 a pixel" 'v == "10.0000"' "$(kv_get checker am1-uniform-r3 rays)"
expect "checker am2-uniform-r1: corners" 'v == "1.0592"' "$(kv_get checker am2-uniform-r1 rays)"
expect "checker am2-uniform-r2: corners + 5" 'v == "6.0592"' "$(kv_get checker am2-uniform-r2 rays)"
expect "checker am2-uniform-r3: corners + 21" 'v == "22.0592"' "$(kv_get checker am2-uniform-r3 rays)"
a2=$(kv_get checker am2-default rays)
expect "checker am2-default refines some squares" 'v + 0 > 1.0592 && v + 0 < 22.0592' "$a2"
a1=$(kv_get checker am1-default rays)
# +AM1 adds 9 samples to each supersampled pixel
expect "checker am1-default supersamples whole pixels" \
	'v + 0 > 1 && v + 0 < 10 && ((v - 1) * 1200 / 9) % 1 < 0.01' "$a1"
p1=$(kv_get checker am2-uniform-r1 psnr)
expect "checker am2-default beats its corners alone" "v + 0 > $p1 + 3" \
	"$(kv_get checker am2-default psnr)"
p0=$(kv_get checker noaa psnr)
expect "checker am1-default beats noaa" "v + 0 > $p0 + 3" "$(kv_get checker am1-default psnr)"

for bad in am2-a1.5:0..1 am1-default-r0:1..9 am2-bogus:a\<threshold\>; do
	name=${bad%%:*} want=${bad#*:}
	if "$HARNESS" --scene flat --size 8x8 --method "$name" >/dev/null 2>"$work/bad"; then
		echo "FAIL $name accepted"
		fail=1
	elif grep -q -- "$want" "$work/bad"; then
		echo "ok   $name refused: $(head -1 "$work/bad")"
	else
		echo "FAIL $name refused without naming $want: $(cat "$work/bad")"
		fail=1
	fi
done

# playback-speedup over the committed shadows field, with a copy of noaa
# posing as a kernel row: at most stock's left end ("<")
"$HARNESS" --field "$FIELDS/shadows-80x60-s8.exr" --scale 8 --stock --method noaa \
	--method fast --format kv >"$work/sh" || exit 99
grep ' method=noaa ' "$work/sh" | sed 's/ method=noaa / method=copy /' >>"$work/sh"
if ! "$top_srcdir/tests/harness/playback-speedup" "$work/sh" >"$work/su" 2>&1; then
	echo "FAIL playback-speedup: $(cat "$work/su")"
	fail=1
fi
cat "$work/su"
expect "playback-speedup: fast gets a speed-up" 'v ~ /^[<>]?[0-9]+\.[0-9][0-9]$/' \
	"$(awk '$2 == "fast" { print $5 }' "$work/su")"
expect "playback-speedup: noaa's copy at the left end" 'v ~ /^</' \
	"$(awk '$2 == "copy" { print $5 }' "$work/su")"

# no rows, or a line that is not one: exit 2 with a message
for input in "" "not a row"; do
	printf '%s\n' "$input" | "$top_srcdir/tests/harness/playback-speedup" >/dev/null 2>"$work/err"
	rc=$?
	expect "playback-speedup refuses '$input' with 2 and a message" \
		"v == 2 && $(wc -c <"$work/err") > 0" "$rc"
done

[ $kernel_failed -eq 0 ] || fail=1
exit $fail
