#!/bin/sh
# build-deb.sh - Debian packages of POV-Ray with the flipaa patch series
# (make deb), from Debian's own povray source package.
#
# Usage: build-deb.sh --srcdir TOP_SRCDIR --builddir TOP_BUILDDIR
#
# Steps:
#   1. the source package povray 1:3.7.0.10-2, downloaded and checked as
#      for make povray (build-povray.sh --fetch-only, same cache);
#   2. extracted into TOP_BUILDDIR/build/deb/povray-3.7.0.10;
#   3. the series of patches/ appended to debian/patches (quilt, DEP-3
#      headers as they are), after one more patch generated here,
#      flipaa-library.patch, which adds libflipaa's sources, povray-farm and
#      a Makefile for them under flipaa/;
#   4. debian/rules: libflipaa built before configure, configure given
#      --with-libflipaa=flipaa, povray-farm and flipaa-stats installed
#      beside /usr/bin/povray; a changelog entry for version
#      1:3.7.0.10-2+flipaa1;
#   5. dpkg-buildpackage -b -uc -us (a full compile of POV-Ray: about 15
#      minutes on two cores; DEB_BUILD_OPTIONS is passed through, e.g.
#      nocheck).
#
# The packages land in TOP_BUILDDIR/build/deb/.  `apt install
# ./povray_1%3a3.7.0.10-2+flipaa1_*.deb` replaces Debian's povray (the
# version sorts after it); `apt install --allow-downgrades
# povray=1:3.7.0.10-2` brings Debian's back.

set -eu

srcdir=
builddir=
while [ $# -gt 0 ]; do
	case "$1" in
		--srcdir) srcdir=$2; shift 2 ;;
		--builddir) builddir=$2; shift 2 ;;
		-h|--help) sed -n '2,26p' "$0"; exit 0 ;;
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

# 1. the source package
dsc=$(sh "$srcdir/patches/build-povray.sh" --srcdir "$srcdir" --builddir "$builddir" --fetch-only | tail -n 1)
[ -f "$dsc" ] || die "build-povray.sh --fetch-only gave no source package"

# 2. extract
rm -rf "$out"
mkdir -p "$out"
say "extracting $(basename "$dsc")"
dpkg-source -x "$dsc" "$tree" >"$out/extract.log" 2>&1 || { cat "$out/extract.log" >&2; die "dpkg-source -x failed"; }
rm -f "$out"/povray_*.orig.tar.gz

# 3. debian/patches: the library as a patch, then the series
lib=$out/lib-patch
mkdir -p "$lib/a" "$lib/b/flipaa/src"
for f in "$srcdir"/src/*.c "$srcdir"/src/*.h; do
	cp "$f" "$lib/b/flipaa/src/"
done
cp "$srcdir/farm/povray-farm" "$lib/b/flipaa/povray-farm"
cat >"$lib/b/flipaa/Makefile" <<'EOF'
# Builds libflipaa (lib/libflipaa.a, include/flipaa.h) for POV-Ray's
# configure --with-libflipaa=flipaa, and flipaa-stats.  Flags as in
# libflipaa's own build: the kernels must give the same bits on every ISA.
FA_CFLAGS = -std=c11 -ffp-contract=off -fno-fast-math -O2 $(CPPFLAGS) $(CFLAGS)
ARCH := $(shell uname -m)
ifneq (,$(filter x86_64 i386 i486 i586 i686,$(ARCH)))
FA_CFLAGS += -DFLIPAA_HAVE_X86=1
LIBSRC = $(filter-out src/flipaa-stats.c,$(wildcard src/*.c))
else
LIBSRC = $(filter-out src/flipaa-stats.c src/kernels_sse2.c src/kernels_sse41.c,$(wildcard src/*.c))
endif
LIBOBJ = $(LIBSRC:.c=.o)

all: lib/libflipaa.a include/flipaa.h flipaa-stats

src/kernels_sse2.o: FA_ISA = -msse2
src/kernels_sse41.o: FA_ISA = -msse4.1
src/%.o: src/%.c src/flipaa.h src/flipaa_impl.h
	$(CC) $(FA_CFLAGS) $(FA_ISA) -c $< -o $@
lib/libflipaa.a: $(LIBOBJ)
	mkdir -p lib
	$(AR) rcs $@ $(LIBOBJ)
include/flipaa.h: src/flipaa.h
	mkdir -p include
	cp src/flipaa.h $@
flipaa-stats: src/flipaa-stats.c lib/libflipaa.a
	$(CC) $(FA_CFLAGS) $(LDFLAGS) src/flipaa-stats.c lib/libflipaa.a -lm -o $@
clean:
	rm -rf src/*.o lib include flipaa-stats
.PHONY: all clean
EOF
{
	cat <<'EOF'
Description: libflipaa, the adaptive anti-aliasing kernel of Sampling_Method 4
 The C library the flipaa series links POV-Ray against (flipaa/src), a
 Makefile that builds it as flipaa/lib/libflipaa.a with flipaa/include for
 configure --with-libflipaa=flipaa, the flipaa-stats tool, and povray-farm,
 which renders a frame in strips on several machines.  Generated from the
 flipaa tree by patches/build-deb.sh.
Author: flipaa project
Forwarded: not-needed
---
EOF
	(cd "$lib" && diff -ruN a b) || true
} >"$tree/debian/patches/flipaa-library.patch"
echo flipaa-library.patch >>"$tree/debian/patches/series"
for p in $(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$srcdir/patches/series"); do
	cp "$srcdir/patches/$p" "$tree/debian/patches/$p"
	echo "$p" >>"$tree/debian/patches/series"
done
rm -rf "$lib"

# 4. debian/rules and the changelog
python3 - "$tree/debian/rules" <<'EOF'
import sys
p = sys.argv[1]
s = open(p).read()
old = "\tcd unix && ./prebuild.sh\n\tdh_auto_configure -- \\\n"
assert old in s, "debian/rules: configure step not found"
s = s.replace(old, "\t$(MAKE) -C flipaa\n" + old + "\t\t--with-libflipaa=flipaa \\\n")
s += """
# flipaa: povray-farm and flipaa-stats beside /usr/bin/povray
execute_after_dh_auto_install:
\tinstall -m 755 flipaa/povray-farm debian/tmp/usr/bin/povray-farm
\tinstall -m 755 flipaa/flipaa-stats debian/tmp/usr/bin/flipaa-stats

execute_after_dh_auto_clean:
\t-$(MAKE) -C flipaa clean
"""
open(p, "w").write(s)
EOF
grep -q 'execute_after_dh_auto_clean:' "$tree/debian/rules" || die "debian/rules not edited"
{
	echo "povray ($version) unstable; urgency=medium"
	echo
	echo "  * Sampling_Method 4 (+AM4), adaptive anti-aliasing with libflipaa: the"
	echo "    flipaa patch series added to debian/patches; povray-farm and"
	echo "    flipaa-stats."
	echo
	echo " -- flipaa project <flipaa@localhost>  $(date -R)"
	echo
	cat "$tree/debian/changelog"
} >"$tree/debian/changelog.new"
mv "$tree/debian/changelog.new" "$tree/debian/changelog"

# 5. build dependencies and the build
if [ "$(id -u)" = 0 ]; then
	say "build dependencies"
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
		debhelper devscripts equivs >"$out/deps.log" 2>&1 || true
	(cd "$tree" && mk-build-deps -i -r -t "apt-get -y -qq --no-install-recommends" debian/control) \
		>>"$out/deps.log" 2>&1 || { tail -n 20 "$out/deps.log" >&2; die "cannot install the build dependencies"; }
fi
say "dpkg-buildpackage -b (full POV-Ray build; log in $out/build.log)"
jobs=${FLIPAA_JOBS:-2}
(cd "$tree" && DEB_BUILD_OPTIONS="${DEB_BUILD_OPTIONS:-} parallel=$jobs" dpkg-buildpackage -b -uc -us) \
	>"$out/build.log" 2>&1 || { tail -n 40 "$out/build.log" >&2; die "dpkg-buildpackage failed (see $out/build.log)"; }
ls "$out"/*.deb >/dev/null 2>&1 || die "no packages built"
say "done:"
ls -1 "$out"/*.deb
