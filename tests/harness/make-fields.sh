#!/bin/sh
# make-fields.sh - render dense no-AA fields for flipaa-render --field.
#
# Copyright (C) 2026 the flipaa authors.
# SPDX-License-Identifier: AGPL-3.0-or-later
#
# usage: make-fields.sh OUTDIR SCALE WIDTH HEIGHT [SCENE...]
#
# Renders each scene with Debian's stock POV-Ray at SCALE*WIDTH x
# SCALE*HEIGHT, no anti-aliasing, no jitter, OpenEXR output (linear, half
# float, unclamped), into OUTDIR/<name>-<WIDTH>x<HEIGHT>-s<SCALE>.exr.
# POV-Ray runs in a scratch directory so it leaves nothing behind.  SCENE is
# a path relative to the Debian examples directory without ".pov" (name: its
# last part), or NAME=FILE.pov with FILE an absolute path; default: the fast
# ones below.  FIELD_POV_OPTIONS adds POV-Ray options (a scene's manifest
# options, say).  Environment: POVRAY_STOCK (default /usr/bin/povray),
# POVRAY_EXAMPLES (default /usr/share/povray-3.7/scenes), POVRAY_INCLUDE
# (default /usr/share/povray-3.7/include), POVRAY_THREADS (default 1).
# Existing outputs are kept (delete them to re-render).
# Exit: 0 ok, 77 POV-Ray or the examples are not installed, 99 render error.
set -eu

if [ $# -lt 4 ]; then
	echo "usage: $0 OUTDIR SCALE WIDTH HEIGHT [SCENE...]" >&2
	exit 99
fi
outdir=$1 scale=$2 width=$3 height=$4
shift 4
povray=${POVRAY_STOCK:-/usr/bin/povray}
scenes_dir=${POVRAY_EXAMPLES:-/usr/share/povray-3.7/scenes}
include_dir=${POVRAY_INCLUDE:-/usr/share/povray-3.7/include}
threads=${POVRAY_THREADS:-1}

if [ ! -x "$povray" ]; then
	echo "make-fields: $povray not found (Debian package povray)" >&2
	exit 77
fi
if [ $# -eq 0 ]; then
	set -- templates/Basic_Scenes/Checkered_plane lights/shadows advanced/bwstripe
fi

mkdir -p "$outdir"
outdir=$(cd "$outdir" && pwd)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/flipaa-fields.XXXXXX")
trap 'rm -rf "$scratch"' EXIT INT TERM

dw=$((scale * width))
dh=$((scale * height))
for s in "$@"; do
	case "$s" in
	*=/*) name=${s%%=*} pov=${s#*=} ;;
	*) name=$(basename "$s") pov="$scenes_dir/$s.pov" ;;
	esac
	if [ ! -r "$pov" ]; then
		echo "make-fields: $pov not found (Debian package povray-examples)" >&2
		exit 77
	fi
	out="$outdir/$name-${width}x${height}-s$scale.exr"
	if [ -s "$out" ]; then
		echo "make-fields: $out exists"
		continue
	fi
	echo "make-fields: $name at ${dw}x${dh}"
	if ! (cd "$scratch" && "$povray" +I"$pov" +W$dw +H$dh -A -J +FE +O"$scratch/field.exr" \
			-D -P -V +WT"$threads" +L"$(dirname "$pov")" +L"$include_dir" \
			${FIELD_POV_OPTIONS:-} >"$scratch/log" 2>&1); then
		tail -20 "$scratch/log" >&2
		echo "make-fields: POV-Ray failed on $pov" >&2
		exit 99
	fi
	mv "$scratch/field.exr" "$out"
done
