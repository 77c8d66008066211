#!/bin/sh
# build-deb.sh - Debian packages of POV-Ray with the flipaa patch series
# (make deb), from Debian's own povray source package.
#
# Usage: build-deb.sh --flipaa-dist TARBALL [--srcdir TOP_SRCDIR]
#                     [--builddir TOP_BUILDDIR]
#
# TARBALL is flipaa's own source distribution (make dist-gzip; make deb
# makes it and passes it here).
#
# How the package carries libflipaa: built into povray, linked statically,
# as make povray links it (patches/0001: a --with-libflipaa directory's
# libflipaa.a is linked by file name).  POV-Ray is libflipaa's only user,
# its ABI is not frozen (version-info 0:0:0) and an +AM4 image depends on
# the kernels' exact bits, so a shared libflipaa package updated apart from
# povray could change images.  The library's source is a second upstream
# tarball of the source package (format 3.0 (quilt) component "flipaa",
# unpacked in flipaa/), built with flipaa's own configure and Makefile.
#
# Steps:
#   1. the source package povray 1:3.7.0.10-2, downloaded and checked as
#      for make povray (build-povray.sh --fetch-only, same cache);
#   2. extracted into TOP_BUILDDIR/build/deb/povray-3.7.0.10, TARBALL
#      beside it as povray_3.7.0.10.orig-flipaa.tar.gz and unpacked in
#      the tree's flipaa/;
#   3. the series of patches/ copied to debian/patches/flipaa/ and appended
#      to debian/patches/series (quilt; their DEP-3 headers as they are);
#   4. debian/rules: libflipaa (static) and flipaa-stats built before
#      POV-Ray's configure, which is given --with-libflipaa=flipaa;
#      povray-farm and flipaa-stats installed beside /usr/bin/povray;
#      debian/control: povray suggests what povray-farm runs on; a
#      changelog entry for version 1:3.7.0.10-2+flipaa1;
#   5. when root, the build dependencies (apt-get build-dep on the tree);
#   6. dpkg-buildpackage -B -uc -us: the architecture-dependent package
#      povray only (the others, povray-includes, fonts-povray, povray-doc,
#      povray-examples, are Debian's unchanged and depend on povray without
#      a version).  A full compile of POV-Ray, through ccache when
#      installed (cache as for make povray).  DEB_BUILD_OPTIONS is passed
#      through (default nocheck: make check-deb tests the package), with
#      parallel=FLIPAA_JOBS (default 2) added.
#
# The package lands in TOP_BUILDDIR/build/deb/.  `apt install
# ./povray_3.7.0.10-2+flipaa1_*.deb` replaces Debian's povray (the
# version sorts after it); `apt install --allow-downgrades
# povray=1:3.7.0.10-2` brings Debian's back.

set -eu

srcdir=
builddir=
dist=
while [ $# -gt 0 ]; do
	case "$1" in
		--srcdir) srcdir=$2; shift 2 ;;
		--builddir) builddir=$2; shift 2 ;;
		--flipaa-dist) dist=$2; shift 2 ;;
		-h|--help) sed -n '2,44p' "$0"; exit 0 ;;
		*) echo "build-deb.sh: unknown argument '$1'" >&2; exit 2 ;;
	esac
done
[ -n "$srcdir" ] || srcdir=$(cd "$(dirname "$0")/.." && pwd)
[ -n "$builddir" ] || builddir=$srcdir
srcdir=$(cd "$srcdir" && pwd)
builddir=$(cd "$builddir" && pwd)

version=1:3.7.0.10-2+flipaa1
out=$builddir/build/deb
tree=$out/povray-3.7.0.10
start_time=$(date +%s)
say() { echo "build-deb: [$(($(date +%s) - start_time)) s] $*"; }
die() { echo "build-deb: error: $*" >&2; exit 1; }

[ -n "$dist" ] || die "--flipaa-dist TARBALL is required (make deb makes it with make dist-gzip)"
[ -f "$dist" ] || die "no flipaa source tarball $dist"
dist=$(cd "$(dirname "$dist")" && pwd)/$(basename "$dist")

# 1. the source package
dsc=$(sh "$srcdir/patches/build-povray.sh" --srcdir "$srcdir" --builddir "$builddir" --fetch-only | tail -n 1)
[ -f "$dsc" ] || die "build-povray.sh --fetch-only gave no source package"

# 2. extract; the flipaa component
rm -rf "$out"
mkdir -p "$out"
say "extracting $(basename "$dsc")"
dpkg-source -x "$dsc" "$tree" >"$out/extract.log" 2>&1 || { cat "$out/extract.log" >&2; die "dpkg-source -x failed"; }
cp "$dist" "$out/povray_3.7.0.10.orig-flipaa.tar.gz"
mkdir "$tree/flipaa"
tar -xzf "$dist" -C "$tree/flipaa" --strip-components=1 || die "cannot unpack $dist"

# 3. debian/patches: the series
mkdir -p "$tree/debian/patches/flipaa"
for p in $(sh "$srcdir/patches/build-povray.sh" --srcdir "$srcdir" --list-patches); do
	cp "$srcdir/patches/$p" "$tree/debian/patches/flipaa/$p"
	echo "flipaa/$p" >>"$tree/debian/patches/series"
done

# 4. debian/rules, debian/control, the changelog
python3 - "$tree/debian/rules" "$tree/debian/control" <<'PY'
import sys
rules, control = sys.argv[1], sys.argv[2]
s = open(rules).read()
old = "\tdh_auto_configure -- \\\n"
assert s.count(old) == 1, "debian/rules: dh_auto_configure not found"
s = s.replace(old, old + "\t\t--with-libflipaa=flipaa \\\n")
s += """
# flipaa: libflipaa (static) and flipaa-stats from the flipaa component,
# with flipaa's own build, in flipaa/include and flipaa/lib where POV-Ray's
# configure --with-libflipaa=flipaa looks for them; -O3 after Debian's
# flags, as flipaa's configure defaults to (same images, fewer instructions)
execute_before_dh_auto_configure:
\tcd flipaa && ./configure --prefix=/usr --disable-shared --with-pic \\
\t\tCFLAGS="$(CFLAGS) -O3" CPPFLAGS="$(CPPFLAGS)" LDFLAGS="$(LDFLAGS)"
\t$(MAKE) -C flipaa src/libflipaa.la src/flipaa-stats
\tmkdir -p flipaa/include flipaa/lib
\tcp flipaa/src/flipaa.h flipaa/include/flipaa.h
\tcp flipaa/src/.libs/libflipaa.a flipaa/lib/libflipaa.a

# povray-farm and flipaa-stats beside /usr/bin/povray (povray.install
# takes usr/bin); automake installs the library first for the program,
# but it is linked into povray and has no package of its own
execute_after_dh_auto_install:
\t$(MAKE) -C flipaa install-binPROGRAMS install-binSCRIPTS DESTDIR=$(CURDIR)/debian/tmp
\trm -f debian/tmp/usr/lib/libflipaa.a debian/tmp/usr/lib/libflipaa.la
"""
# and cleaned with Debian's own steps
old = "execute_after_dh_auto_clean:\n"
assert s.count(old) == 1, "debian/rules: execute_after_dh_auto_clean not found"
s = s.replace(old, old + "\tif [ -f flipaa/Makefile ]; then $(MAKE) -C flipaa distclean; fi\n"
              "\trm -rf flipaa/include flipaa/lib\n")
open(rules, "w").write(s)

c = open(control).read()
old = "Suggests: povray-doc, povray-examples\n"
assert c.count(old) == 1, "debian/control: povray's Suggests not found"
# povray-farm stitches with oiiotool and runs on GNU parallel or Slurm
c = c.replace(old, "Suggests: povray-doc, povray-examples, openimageio-tools, parallel, slurm-client\n")
open(control, "w").write(c)
PY
{
	echo "povray ($version) bookworm; urgency=medium"
	echo
	echo "  * Sampling_Method 4 (+AM4), adaptive anti-aliasing with libflipaa: the"
	echo "    flipaa patch series in debian/patches/flipaa, libflipaa (linked"
	echo "    statically) from the flipaa component; povray-farm and flipaa-stats."
	echo
	echo " -- flipaa project <flipaa@localhost>  $(date -R)"
	echo
	cat "$tree/debian/changelog"
} >"$tree/debian/changelog.new"
mv "$tree/debian/changelog.new" "$tree/debian/changelog"

# 5. build dependencies
if [ "$(id -u)" = 0 ] && ! (cd "$tree" && dpkg-checkbuilddeps -B) >/dev/null 2>&1; then
	say "installing the build dependencies (apt-get build-dep; log in $out/deps.log)"
	DEBIAN_FRONTEND=noninteractive apt-get build-dep -y --no-install-recommends "$tree" >"$out/deps.log" 2>&1 ||
		{ apt-get update >>"$out/deps.log" 2>&1 &&
		  DEBIAN_FRONTEND=noninteractive apt-get build-dep -y --no-install-recommends "$tree" >>"$out/deps.log" 2>&1; } ||
		{ tail -n 20 "$out/deps.log" >&2; die "cannot install the build dependencies"; }
fi

# 6. the build
if command -v ccache >/dev/null 2>&1; then
	CXX="ccache g++"
	CCACHE_DIR=${FLIPAA_CCACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/flipaa/ccache}
	CCACHE_BASEDIR=$tree
	CCACHE_NOHASHDIR=1
	mkdir -p "$CCACHE_DIR"
	export CXX CCACHE_DIR CCACHE_BASEDIR CCACHE_NOHASHDIR
fi
jobs=${FLIPAA_JOBS:-2}
opts=${DEB_BUILD_OPTIONS-nocheck}
case " $opts " in
	*" parallel="*) ;;
	*) opts="$opts parallel=$jobs" ;;
esac
say "dpkg-buildpackage -B, DEB_BUILD_OPTIONS='$opts' (full POV-Ray build; log in $out/build.log)"
(cd "$tree" && DEB_BUILD_OPTIONS=$opts dpkg-buildpackage -B -uc -us) \
	>"$out/build.log" 2>&1 || { tail -n 40 "$out/build.log" >&2; die "dpkg-buildpackage failed (see $out/build.log)"; }
ls "$out"/povray_*.deb >/dev/null 2>&1 || die "no package built"
say "done:"
ls -1 "$out"/*.deb
