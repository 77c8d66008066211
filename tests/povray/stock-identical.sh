#!/bin/sh
# The patched POV-Ray must render the stock methods (+AM0, +AM1, +AM2, and
# no anti-aliasing) pixel-identical to Debian's /usr/bin/povray.
. "${top_srcdir:-$(dirname "$0")/../..}/tests/povray/common.sh"

require_patched
require_debian_povray
require_tool idiff "openimageio-tools"

scenes="$TEST_SCENES/edges.pov"
for s in objects/primitiv.pov objects/isosurfaces.pov lights/spotlite.pov; do
	[ -f "$POVRAY_EXAMPLES/$s" ] && scenes="$scenes $POVRAY_EXAMPLES/$s"
done

n=0
for scene in $scenes; do
	name=$(basename "$scene" .pov)
	for aa in "-A" "+A0.3 +AM0" "+A0.3 +AM1 +R2" "+A0.3 +AM2" "+A0.1 +AM2 +R2 -J"; do
		tag=$name$(echo "$aa" | tr -d ' +.-')
		# shellcheck disable=SC2086
		render "$POVRAY_STOCK" "$tag.debian.log" +I"$scene" +W80 +H60 +FN +O"$tag.debian.png" $aa ||
			{ fail "$tag: Debian's povray failed"; continue; }
		# shellcheck disable=SC2086
		render "$POVRAY_PATCHED" "$tag.flipaa.log" +I"$scene" +W80 +H60 +FN +O"$tag.flipaa.png" $aa ||
			{ fail "$tag: patched povray failed"; sed -n '$p' "$tag.flipaa.log"; continue; }
		if same_pixels "$tag.debian.png" "$tag.flipaa.png"; then
			pass "$name $aa identical"
		else
			fail "$name $aa: pixels differ from Debian's povray"
		fi
		n=$((n + 1))
	done
done
[ "$n" -ge 5 ] || fail "only $n comparisons ran"
finish
