#!/bin/sh
# deb-install.sh - make check-deb: the package make deb built
# (build/deb/povray_3.7.0.10-2+flipaa1_*.deb), first unpacked into a
# scratch root (dpkg -x: what it carries, and its povray renders +AM4 like
# the build tree's), then installed as a user would (apt install
# ./povray_*.deb): the installed /usr/bin/povray renders the same +AM4
# image as the build tree's povray (idiff -fail 0) and prints no
# configuration warning (it reads Debian's /etc/povray/3.7/povray.conf);
# then Debian's own povray (the version installed before the test, from
# the archive) is installed again and checked: /usr/bin/povray is the file
# of Debian's package and renders +AM4 as method 2, as stock does.  The reinstall of
# Debian's povray also runs from a trap when the test fails or is stopped
# half-way, so the machine is never left with the flipaa build as
# /usr/bin/povray.  Needs root (or sudo) and Debian's povray .deb, which
# is downloaded once (apt-get download) into the cache make povray uses.
. "$(dirname "$0")/common.sh"

require_patched
require_tool idiff "openimageio-tools"
deb=$(ls "$top_builddir"/build/deb/povray_*+flipaa*_*.deb 2>/dev/null | head -n 1)
[ -n "$deb" ] || hard_error "no package in $top_builddir/build/deb (make deb)"
if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
apt_install() {
	DEBIAN_FRONTEND=noninteractive $SUDO apt install -y "$@" </dev/null
}

scene=$TEST_SCENES/edges.pov
args="+I$scene +W96 +H72 +A0.3 +AM4 +APhigh"
# shellcheck disable=SC2086
render "$POVRAY_PATCHED" tree.log $args +Otree.png || { cat tree.log; hard_error "tree render failed"; }

# no_config_warning LOG: POV-Ray found and read the system povray.conf
no_config_warning() {
	if grep -q -e "cannot open the system configuration file" -e "I/O restrictions are disabled" "$1"; then
		fail "$2: configuration warning"
		grep -e configuration -e restrictions "$1"
	else
		pass "$2: no configuration warning (system povray.conf read)"
	fi
}

# 1. the package's contents, unpacked into a scratch root
mkdir root
dpkg -x "$deb" root || hard_error "dpkg -x $deb failed"
for t in povray povray-farm flipaa-stats; do
	if [ -x root/usr/bin/$t ]; then pass "package has /usr/bin/$t"; else fail "package lacks /usr/bin/$t"; fi
done
# shellcheck disable=SC2086
if render root/usr/bin/povray unpacked.log $args +Ounpacked.png && same_pixels tree.png unpacked.png; then
	pass "unpacked povray +AM4 = the build tree's"
else
	fail "unpacked povray +AM4 differs from the build tree's (or failed)"
	tail -n 5 unpacked.log
fi

# 2. Debian's povray, to come back to: the one installed now (Debian's
# 1:3.7.0.10-2, or a rebuild of it such as bookworm's +b2), its .deb
# downloaded once
stock_version=$(dpkg-query -W -f='${Version}' povray 2>/dev/null)
case "$stock_version" in
	1:3.7.0.10-2|1:3.7.0.10-2+b[0-9]*) ;;
	*) hard_error "Debian's povray 1:3.7.0.10-2 must be installed before the test, not '${stock_version:-none}'" ;;
esac
arch=$(dpkg --print-architecture)
stock_deb=${XDG_CACHE_HOME:-$HOME/.cache}/flipaa/deb/povray_$(echo "$stock_version" | sed 's/:/%3a/')_$arch.deb
if [ ! -f "$stock_deb" ]; then
	mkdir -p "$(dirname "$stock_deb")"
	# apt checks the file against the archive's signed index
	(cd "$(dirname "$stock_deb")" && apt-get download "povray=$stock_version") >download.log 2>&1 ||
		{ cat download.log; hard_error "cannot download Debian's povray $stock_version"; }
fi
[ -f "$stock_deb" ] || hard_error "no $stock_deb after apt-get download"
mkdir stock-root
dpkg -x "$stock_deb" stock-root || hard_error "dpkg -x $stock_deb failed"
cmp -s stock-root/usr/bin/povray /usr/bin/povray ||
	hard_error "/usr/bin/povray is not the file of Debian's $stock_deb"

# from here on Debian's povray comes back however the test ends
restore_stock() {
	apt_install --allow-downgrades "$stock_deb" >restore.log 2>&1
}
restored=no
on_exit() {
	if [ "$restored" = no ]; then
		echo "restoring Debian's povray $stock_version (trap)"
		restore_stock || { tail -n 20 restore.log; echo "ERROR: could not restore Debian's povray"; }
		dpkg-query -W -f='povray ${Version} installed\n' povray
	fi
	rm -rf "$scratch"
}
trap on_exit EXIT
trap 'exit 130' HUP INT TERM

# 3. the package installed as a user would
start=$(date +%s)
case $deb in
	/*) ;;
	*) deb=./$deb ;;
esac
apt_install "$deb" >apt.log 2>&1 || { tail -n 20 apt.log; hard_error "apt install $deb failed"; }
if [ "$(dpkg-query -W -f='${Version}' povray)" = 1:3.7.0.10-2+flipaa1 ]; then
	pass "apt install $(basename "$deb"): povray $(dpkg-query -W -f='${Version}' povray) installed"
else
	fail "apt install did not install povray 1:3.7.0.10-2+flipaa1"
fi
for t in povray-farm flipaa-stats; do
	if [ -x /usr/bin/$t ]; then pass "/usr/bin/$t installed"; else fail "/usr/bin/$t not installed"; fi
done
# shellcheck disable=SC2086
if render /usr/bin/povray inst.log $args +Oinst.png && same_pixels tree.png inst.png; then
	pass "installed /usr/bin/povray +AM4 = the build tree's"
else
	fail "installed /usr/bin/povray +AM4 differs from the build tree's (or failed)"
	tail -n 5 inst.log
	idiff tree.png inst.png 2>&1 | tail -n 3
fi
no_config_warning tree.log "the build tree's povray"
no_config_warning inst.log "the installed /usr/bin/povray"

# 4. Debian's povray again
restore_stock || { tail -n 20 restore.log; hard_error "apt install $stock_deb failed"; }
restored=yes
if [ "$(dpkg-query -W -f='${Version}' povray)" = "$stock_version" ] && cmp -s stock-root/usr/bin/povray /usr/bin/povray; then
	pass "Debian's povray $stock_version back: /usr/bin/povray is Debian's file"
else
	fail "Debian's povray not back (povray $(dpkg-query -W -f='${Version}' povray) installed)"
fi
# without +AP, which stock povray refuses as an unknown option
# shellcheck disable=SC2086
if render /usr/bin/povray back.log +I$scene +W96 +H72 +A0.3 +AM4 +Oback.png &&
   grep -q 'Antialiasing.*(Method 2,' back.log && ! grep -q 'Method 4' back.log; then
	pass "/usr/bin/povray renders +AM4 as method 2 again, as stock does"
else
	fail "/usr/bin/povray after the restore: not stock's +AM4 (method 2)"
	grep -i 'method' back.log || tail -n 3 back.log
fi
for t in povray-farm flipaa-stats; do
	if [ -e /usr/bin/$t ]; then fail "/usr/bin/$t left behind"; else pass "/usr/bin/$t removed with the package"; fi
done
echo "installed, tested and restored in $(($(date +%s) - start)) s"
finish
