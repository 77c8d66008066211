#!/bin/sh
# install.sh - make install DESTDIR=<scratch>: libflipaa, flipaa.h,
# flipaa.pc, flipaa-stats, povray-farm and the patched povray (as
# povray-flipaa) land under the prefix; a program builds against the
# installed header and library through pkg-config; the installed povray
# reads Debian's /etc/povray/3.7/povray.conf (no configuration warning, its
# I/O and shell-out restrictions) and renders +AM4 like the tree's
# wrapper, which prints no warning either; the installed povray-farm finds the installed
# povray beside it.
. "$(dirname "$0")/common.sh"

require_patched
require_tool idiff "openimageio-tools"
[ -f /etc/povray/3.7/povray.conf ] || skip "Debian's /etc/povray/3.7/povray.conf not installed (package povray)"

root=$scratch/root
# the configured prefix (flipaa.pc names it), under DESTDIR
prefix=$(sed -n 's/^prefix=//p' "$top_builddir/src/flipaa.pc")
make -s -C "$top_builddir" install DESTDIR="$root" >install.log 2>&1 ||
	{ tail -n 20 install.log; hard_error "make install failed"; }
for f in lib/libflipaa.so lib/libflipaa.a include/flipaa.h lib/pkgconfig/flipaa.pc \
	bin/flipaa-stats bin/povray-farm bin/povray-flipaa; do
	if [ -e "$root$prefix/$f" ]; then pass "installed $prefix/$f"; else fail "missing $prefix/$f"; fi
done

# a program against the installed library, found through pkg-config
cat >use.c <<'EOF'
#include <flipaa.h>
#include <stdio.h>
int main(void)
{
	flipaa_config cfg;
	if (flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST) != FLIPAA_OK)
		return 1;
	puts(FLIPAA_VERSION_STRING);
	return 0;
}
EOF
pc="PKG_CONFIG_PATH=$root$prefix/lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$root"
# shellcheck disable=SC2046
if cc use.c $(env $pc pkg-config --cflags --libs flipaa) -o use >cc.log 2>&1 &&
   LD_LIBRARY_PATH=$root$prefix/lib ./use >use.out && [ -s use.out ]; then
	pass "a program builds and runs against the installed flipaa.pc ($(cat use.out))"
else
	fail "building against the installed library"; cat cc.log
fi

scene=$TEST_SCENES/edges.pov
args="+I$scene +W96 +H72 +A0.3 +AM4"
# shellcheck disable=SC2086
render "$POVRAY_PATCHED" tree.log $args +Otree.png || { cat tree.log; hard_error "tree render failed"; }
# shellcheck disable=SC2086
if render "$root$prefix/bin/povray-flipaa" inst.log $args +Oinst.png && same_pixels tree.png inst.png; then
	pass "installed povray-flipaa +AM4 = the tree's"
else
	fail "installed povray-flipaa differs or failed"; tail -n 5 inst.log
fi
for log in tree.log inst.log; do
	if grep -q -e "cannot open the system configuration file" -e "I/O restrictions are disabled" $log; then
		fail "$log: configuration warning"; grep -e configuration -e restrictions $log
	else
		pass "$log: no configuration warning"
	fi
done
# the binaries look for Debian's system configuration, as /usr/bin/povray does
for b in "$root$prefix/bin/povray-flipaa" "$(dirname "$POVRAY_PATCHED")/../povray-3.7.0.10/unix/povray"; do
	if grep -a -q /etc/povray/3.7/povray.conf "$b"; then
		pass "$(basename "$b") reads /etc/povray/3.7/povray.conf"
	else
		fail "$b does not name /etc/povray/3.7/povray.conf"
	fi
done

POVRAY= FLIPAA_STATS= PATH=$root$prefix/bin:$PATH
export PATH
# shellcheck disable=SC2086
if "$root$prefix/bin/povray-farm" --strips 2 --jobs 2 -- $args +Ofarm.png >farm.log 2>&1 &&
   same_pixels tree.png farm.png; then
	pass "installed povray-farm with the installed povray-flipaa = the tree's render"
else
	fail "installed povray-farm"; cat farm.log
fi
finish
