#!/bin/sh
# bench-farm.sh - what splitting a frame costs (make bench-farm): one
# scene rendered on one machine (+WT1) and through povray-farm (GNU
# parallel, +WT1 per strip) with 2 strips on 1 and on 2 job slots and with
# 4 strips on 2; wall times, their ratios to the one-machine render, the
# camera rays of all strips against the one-machine render's, the reduce
# and stitch times, and the sizes of the hand-off files.
#
# Usage: bench-farm.sh [SCENE [W H [PRESET]]]  (default: the showcase's
# chess2 without focal blur, 320x240, fast)
set -eu

top=$(cd "$(dirname "$0")/.." && pwd)
bin=${POVRAY_BIN:-$top/build/povray/bin}
[ -x "$bin/povray" ] || { echo "bench-farm: no $bin/povray (make povray)" >&2; exit 1; }
scene=${1:-$top/povray-scenes/wrap/chess2_nofb.pov}
w=${2:-320}
h=${3:-240}
preset=${4:-fast}
work=$(mktemp -d "${TMPDIR:-/tmp}/flipaa-bench-farm.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
# the default scene wraps Debian's example, found through the library path
printf 'Library_Path=/usr/share/povray-3.7/include\nLibrary_Path=/usr/share/povray-3.7/scenes/advanced\n' >bench.ini
POVINI=$work/bench.ini
export POVINI

now() { date +%s.%N; }
rays_of() { # LOG...: Pixels + Samples summed over the logs
	sed -n 's/^ *Pixels: *\([0-9]*\) *Samples: *\([0-9]*\).*/\1 \2/p' "$@" | awk '{ s += $1 + $2 } END { print s + 0 }'
}
opts="+I$scene +W$w +H$h +A0.3 +AM4 +AP$preset +WT1"

t0=$(now)
# shellcheck disable=SC2086
"$bin/povray" $opts -D +Oone.png >one.log 2>&1
t1=$(now)
one=$(echo "$t1 - $t0" | bc)
one_rays=$(rays_of one.log)
echo "scene $(basename "$scene") ${w}x$h, preset $preset, +WT1 per render"
printf '%-26s %8s %7s %10s %7s\n' run "wall s" ratio rays "rays x"
printf '%-26s %8.2f %7.2f %10d %7.4f\n' "one machine" "$one" 1 "$one_rays" 1

for run in "2 1" "2 2" "4 2"; do
	n=${run% *}
	j=${run#* }
	t0=$(now)
	# shellcheck disable=SC2086
	"$bin/povray-farm" --strips "$n" --jobs "$j" --keep -- $opts +Ofarm$n-$j.png >farm$n-$j.log 2>&1
	t1=$(now)
	wall=$(echo "$t1 - $t0" | bc)
	for d in .povray-farm-farm$n-$j-*; do
		[ -d "$d" ] && state=$d
	done
	rays=$(rays_of "$state"/strip-*-presample.log "$state"/strip-*-render.log)
	cmp -s one.png farm$n-$j.png || idiff -q -fail 0 one.png farm$n-$j.png >/dev/null ||
		echo "bench-farm: farm$n-$j.png differs from one.png" >&2
	printf '%-26s %8.2f %7.2f %10d %7.4f\n' "$n strips, $j job slot(s)" "$wall" \
		"$(echo "$wall / $one" | bc -l)" "$rays" "$(echo "$rays / $one_rays" | bc -l)"
	sed -n 's/.*\(reduce done in [0-9.]* s\).*(\(.*\))/  \1 (\2)/p; s/.*\(stitch done in [0-9.]* s\).*/  \1/p' "$state/progress"
	echo "  samples files: $(du -cb "$state"/strip-*.samples | tail -n 1 | cut -f1) bytes ($(echo "$(du -cb "$state"/strip-*.samples | tail -n 1 | cut -f1) / ($w * $h)" | bc -l | cut -c1-5) per pixel)"
	rm -rf "$state" "$state"-strip-*
done
