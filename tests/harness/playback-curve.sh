#!/bin/sh
# playback-curve.sh - the corpus against stock's curve, in playback.
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
#
# usage: playback-curve.sh BINARY SRCDIR FIELDDIR [WIDTH HEIGHT [SCALE]]
#
# Renders an 8x dense field of every corpus scene (povray-scenes/manifest;
# not the ones tagged slow, flat or alpha) into FIELDDIR with make-fields.sh
# (stock POV-Ray, once: existing fields are kept), plays stock's seven
# settings, noaa and the presets fast, high and corners on each (jitter 1,
# cap 0.3: +A0.3's), and prints playback-speedup's table: the
# stock-equivalent speed-up in rays per scene, median and worst.  Default
# 160x120, scale 8 (17 fields: 57 s the first time on a 2-core machine,
# 10 s once the fields are there).  A screen, not the measure: the corpus
# report renders in POV-Ray (HACKING, "Against stock's whole curve", on how
# far the two agree).
# Exit: 0, or 0 with a note when POV-Ray or the examples are missing.
set -u
if [ $# -lt 3 ]; then
	echo "usage: $0 BINARY SRCDIR FIELDDIR [WIDTH HEIGHT [SCALE]]" >&2
	exit 2
fi
bin=$1 srcdir=$(cd "$2" && pwd) fielddir=$3
width=${4:-160} height=${5:-120} scale=${6:-8}
examples=${POVRAY_EXAMPLES:-/usr/share/povray-3.7/scenes}
manifest=$srcdir/povray-scenes/manifest
rows=$(mktemp "${TMPDIR:-/tmp}/flipaa-curve.XXXXXX") || exit 1
trap 'rm -f "$rows"' EXIT INT TERM

tab=$(printf '\t')
grep -v '^#' "$manifest" | while IFS="$tab" read -r name scene opts tags; do
	[ -n "$name" ] || continue
	case ",$tags," in *,slow,*|*,flat,*|*,alpha,*) continue ;; esac
	# the manifest's {examples}, and its scene paths relative to povray-scenes/
	scene=$(printf '%s' "$scene" | sed "s|{examples}|$examples|g")
	case "$scene" in /*) ;; *) scene=$srcdir/povray-scenes/$scene ;; esac
	[ "$opts" = - ] && opts=
	opts=$(printf '%s' "$opts" | sed "s|{examples}|$examples|g")
	FIELD_POV_OPTIONS=$opts $SHELL "$srcdir/tests/harness/make-fields.sh" \
		"$fielddir" "$scale" "$width" "$height" "$name=$scene" >&2 || exit $?
	"$bin" --field "$fielddir/$name-${width}x${height}-s$scale.exr" --scale "$scale" \
		--jitter 1 --thr-cap 0.3 --stock --method noaa --method fast --method high --method corners \
		--format kv >>"$rows" || exit 1
done
rc=$?
if [ $rc -eq 77 ]; then
	echo "playback-curve: POV-Ray or the examples are missing; not measured"
	exit 0
fi
[ $rc -eq 0 ] || exit $rc
echo "Stock-equivalent speed-up in rays, playback of ${scale}x fields at ${width}x${height} (fast*, high*, corners*: jitter 1, cap 0.3)"
python3 "$srcdir/tests/harness/playback-speedup" "$rows"
