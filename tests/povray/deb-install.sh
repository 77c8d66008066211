#!/bin/sh
# deb-install.sh - make check-deb: the package make deb built, unpacked
# into a scratch root (dpkg -x), renders +AM4 pixel-identical to the build
# tree's povray, reads Debian's /etc/povray/3.7/povray.conf without a
# configuration warning, and carries povray-farm and flipaa-stats.  With
# FLIPAA_DEB_INSTALL=1 (as root) it also installs the package with apt,
# renders with /usr/bin/povray and installs Debian's povray again.
. "$(dirname "$0")/common.sh"

require_patched
require_tool idiff "openimageio-tools"
deb=$(ls "$top_builddir"/build/deb/povray_*+flipaa*_*.deb 2>/dev/null | head -n 1)
[ -n "$deb" ] || skip "no package built (make deb)"

mkdir root
dpkg -x "$deb" root || hard_error "dpkg -x $deb failed"
for t in povray povray-farm flipaa-stats; do
	if [ -x root/usr/bin/$t ]; then pass "package has /usr/bin/$t"; else fail "package lacks /usr/bin/$t"; fi
done

scene=$TEST_SCENES/edges.pov
args="+I$scene +W96 +H72 +A0.3 +AM4 +APhigh"
# shellcheck disable=SC2086
render "$POVRAY_PATCHED" tree.log $args +Otree.png || { cat tree.log; hard_error "tree render failed"; }
# shellcheck disable=SC2086
if render root/usr/bin/povray pkg.log $args +Opkg.png && same_pixels tree.png pkg.png; then
	pass "packaged povray +AM4 = the build tree's"
else
	fail "packaged povray +AM4 differs from the build tree's (or failed)"
	tail -n 5 pkg.log
fi
for log in tree.log pkg.log; do
	if grep -q -e "cannot open the system configuration file" -e "I/O restrictions are disabled" $log; then
		fail "$log: configuration warning"; grep -e configuration -e restrictions $log
	else
		pass "$log: no configuration warning (system povray.conf read)"
	fi
done

if [ "${FLIPAA_DEB_INSTALL:-}" = 1 ]; then
	[ "$(id -u)" = 0 ] || hard_error "FLIPAA_DEB_INSTALL=1 needs root"
	stock=$(dpkg-query -W -f='${Version}' povray)
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$deb" >apt.log 2>&1 || { tail apt.log; hard_error "apt install failed"; }
	# shellcheck disable=SC2086
	if render /usr/bin/povray inst.log $args +Oinst.png && same_pixels tree.png inst.png; then
		pass "installed /usr/bin/povray +AM4 = the build tree's"
	else
		fail "installed /usr/bin/povray +AM4 differs or failed"
	fi
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --allow-downgrades "povray=$stock" >apt.log 2>&1 ||
		{ tail apt.log; hard_error "could not reinstall povray $stock"; }
	if [ "$(dpkg-query -W -f='${Version}' povray)" = "$stock" ] &&
	   ! render /usr/bin/povray back.log $args +Oback.png 2>/dev/null; then
		pass "Debian's povray $stock back (it refuses +AM4... as stock does)"
	else
		fail "Debian's povray not restored"
	fi
fi
finish
