#!/bin/sh
# build-povray.sh - build POV-Ray 3.7 (Debian's source package) with the
# flipaa patch series, linked statically against libflipaa.
#
# Usage: build-povray.sh --srcdir TOP_SRCDIR --builddir TOP_BUILDDIR
#                        [--sanitize address|thread | --profile]
#        build-povray.sh --list-patches
#        build-povray.sh --fetch-only   (steps 1 and 2; prints the .dsc)
#
# --list-patches prints the patch files patches/series names, in order, one
# a line, and exits (patches/povray.am takes the list from here).
#
# --sanitize builds a second, instrumented POV-Ray for the hard-case tests
# (tests/povray/sanitize.sh, make check-sanitize): POV-Ray and libflipaa are
# both compiled with -O0 -g and AddressSanitizer + UndefinedBehaviorSanitizer
# (address) or ThreadSanitizer (thread), in build/povray-asan or
# build/povray-tsan beside the normal build, which it leaves alone.  It does
# not match Debian's binary pixel for pixel (other optimisation).
#
# --profile builds a third POV-Ray for perf, in build/povray-prof: the
# normal -O2 build (the same images) with -g and unstripped, linked against
# the same libflipaa, so `perf report` names POV-Ray's and libflipaa's
# functions (HACKING, "Kernel speed"; make povray-prof).
#
# Steps (each one skipped when its result is already there):
#   1. install missing build dependencies with apt-get (only when root);
#   2. fetch the source package povray 1:3.7.0.10-2 from the Debian archive
#      into a cache outside the clone and check its pinned sha256 sums;
#   3. extract it (dpkg-source applies Debian's own patches) into
#      TOP_BUILDDIR/build/povray/povray-3.7.0.10, apply patches/series with
#      patch -p1, copy libflipaa into the tree, run unix/prebuild.sh and
#      configure (redone whenever the series, a patch or this script change);
#   4. make, through ccache with a cache directory outside the clone;
#   5. write TOP_BUILDDIR/build/povray/bin/povray, a wrapper that runs the
#      binary from the tree with Debian's include files, and put
#      povray-farm and flipaa-stats beside it.
#
# Nothing in the configured tree names the clone's path: libflipaa is copied
# to flipaa/ inside the POV-Ray tree and configure is given that relative
# directory, and CCACHE_BASEDIR makes the compiler cache ignore the tree's
# location, so a fresh clone elsewhere rebuilds from the cache.
#
# Environment:
#   XDG_CACHE_HOME        cache root (default ~/.cache); files go to .../flipaa
#   FLIPAA_CCACHE_DIR     ccache directory (default <cache root>/flipaa/ccache)
#   FLIPAA_JOBS           make -j value (default 2)
#   FLIPAA_DEBIAN_MIRROR  archive URL (default: from apt's sources, else
#                         http://deb.debian.org/debian)

set -eu

srcdir=
builddir=
sanitize=
profile=no
list_patches=no
fetch_only=no
while [ $# -gt 0 ]; do
	case "$1" in
		--srcdir) srcdir=$2; shift 2 ;;
		--builddir) builddir=$2; shift 2 ;;
		--sanitize) sanitize=$2; shift 2 ;;
		--profile) profile=yes; shift ;;
		--list-patches) list_patches=yes; shift ;;
		--fetch-only) fetch_only=yes; shift ;;
		-h|--help) sed -n '2,48p' "$0"; exit 0 ;;
		*) echo "build-povray.sh: unknown argument '$1'" >&2; exit 2 ;;
	esac
done
[ -n "$srcdir" ] || srcdir=$(cd "$(dirname "$0")/.." && pwd)
[ -n "$builddir" ] || builddir=$srcdir
srcdir=$(cd "$srcdir" && pwd)
builddir=$(cd "$builddir" && pwd)
patchdir=$srcdir/patches

# the patch series: the files patches/series names ('#' starts a comment)
series=$patchdir/series
if [ ! -f "$series" ]; then
	echo "build-povray.sh: error: no $series" >&2
	exit 1
fi
patches=$(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$series")
if [ "$list_patches" = yes ]; then
	printf '%s\n' $patches
	exit 0
fi

pkg_version=3.7.0.10
deb_revision=2
dsc=povray_${pkg_version}-${deb_revision}.dsc
orig=povray_${pkg_version}.orig.tar.gz
debtar=povray_${pkg_version}-${deb_revision}.debian.tar.xz
sha_dsc=5273a9a9c37483a69abf50cbb0eb46622938cd690ad04cd623644ec0cb62b260
sha_orig=7bee83d9296b98b7956eb94210cf30aa5c1bbeada8ef6b93bb52228bbc83abff
sha_debtar=4e1a7e7fc3de9a64682ea1f437ea779e24ad3bfa067d9ca86870b4787bc9a177

cache=${XDG_CACHE_HOME:-$HOME/.cache}/flipaa
srccache=$cache/src
ccache_dir=${FLIPAA_CCACHE_DIR:-$cache/ccache}
jobs=${FLIPAA_JOBS:-2}

compiled_by="flipaa patch series (patches/build-povray.sh)"
# --prefix=/usr --sysconfdir=/etc as Debian's package: the binary reads
# Debian's /etc/povray/3.7/povray.conf (I/O and shell-out restrictions) and
# its permitted paths name /usr/share/povray-3.7 (only vfe/ sees these)
configure_args="--prefix=/usr --sysconfdir=/etc --disable-optimiz --without-libsdl --without-x --with-boost-thread=boost_thread --with-libflipaa=flipaa"
configure_cxxflags=-O2
configure_ldflags=
case "$sanitize" in
	"") out=$builddir/build/povray ;;
	address)
		out=$builddir/build/povray-asan
		san_flags="-fsanitize=address,undefined -fno-omit-frame-pointer"
		;;
	thread)
		out=$builddir/build/povray-tsan
		san_flags="-fsanitize=thread -fno-omit-frame-pointer"
		;;
	*) echo "build-povray.sh: --sanitize takes address or thread, not '$sanitize'" >&2; exit 2 ;;
esac
if [ "$profile" = yes ]; then
	[ -z "$sanitize" ] || { echo "build-povray.sh: --profile and --sanitize are separate builds" >&2; exit 2; }
	out=$builddir/build/povray-prof
	configure_cxxflags="-O2 -g"
	configure_args="$configure_args --disable-strip"
	compiled_by="$compiled_by, profiling build"
fi
if [ -n "$sanitize" ]; then
	# -O0: the quickest to compile; the tests only render small images
	configure_cxxflags="-O0 -g $san_flags"
	# keep the symbols: sanitizer reports need them
	configure_args="$configure_args --disable-strip"
	configure_ldflags=$san_flags
	compiled_by="$compiled_by, -fsanitize=$sanitize"
fi
tree=$out/povray-$pkg_version

start_time=$(date +%s)
say() { echo "build-povray: [$(($(date +%s) - start_time)) s] $*"; }
die() { echo "build-povray: error: $*" >&2; exit 1; }

# ---------------------------------------------------------------------------
# 1. build dependencies
# ---------------------------------------------------------------------------
deps="g++ make autoconf automake pkg-config libboost-thread-dev libpng-dev
zlib1g-dev libjpeg-dev libtiff-dev libopenexr-dev ccache dpkg-dev patch curl
povray-includes"

if command -v dpkg-query >/dev/null 2>&1; then
	missing=
	for p in $deps; do
		if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
			missing="$missing $p"
		fi
	done
	if [ -n "$missing" ]; then
		if [ "$(id -u)" = 0 ]; then
			say "installing:$missing"
			export DEBIAN_FRONTEND=noninteractive
			# shellcheck disable=SC2086
			apt-get install -y --no-install-recommends $missing ||
				{ apt-get update && apt-get install -y --no-install-recommends $missing; } ||
				die "apt-get could not install:$missing"
		else
			die "missing build dependencies (run as root to install them):$missing"
		fi
	fi
fi

# ---------------------------------------------------------------------------
# 2. the source package, cached outside the clone
# ---------------------------------------------------------------------------
check_sha() { # file sha
	[ -f "$1" ] && [ "$(sha256sum "$1" | cut -d' ' -f1)" = "$2" ]
}

mirror=${FLIPAA_DEBIAN_MIRROR:-}
if [ -z "$mirror" ] && [ -f /etc/apt/sources.list.d/debian.sources ]; then
	mirror=$(sed -n 's/^URIs:[[:space:]]*\([^[:space:]]*\).*/\1/p' /etc/apt/sources.list.d/debian.sources |
		grep -v security | head -n 1)
fi
[ -n "$mirror" ] || mirror=http://deb.debian.org/debian

mkdir -p "$srccache"
for f in "$dsc:$sha_dsc" "$orig:$sha_orig" "$debtar:$sha_debtar"; do
	name=${f%%:*}
	sha=${f#*:}
	if ! check_sha "$srccache/$name" "$sha"; then
		say "downloading $name"
		rm -f "$srccache/$name.part"
		curl -fsSL --retry 3 -o "$srccache/$name.part" "$mirror/pool/main/p/povray/$name" ||
			die "cannot download $mirror/pool/main/p/povray/$name"
		check_sha "$srccache/$name.part" "$sha" || die "sha256 mismatch for $name"
		mv "$srccache/$name.part" "$srccache/$name"
	fi
done

if [ "$fetch_only" = yes ]; then
	echo "$srccache/$dsc"
	exit 0
fi

# ---------------------------------------------------------------------------
# 3. extract, patch, prebuild, configure
# ---------------------------------------------------------------------------
stamp=$( {
	echo "$pkg_version-$deb_revision $configure_args $configure_cxxflags $configure_ldflags $compiled_by"
	cat "$0" "$series"
	for p in $patches; do cat "$patchdir/$p"; done
} | sha256sum | cut -d' ' -f1)

if [ ! -f "$tree/.flipaa-stamp" ] || [ "$(cat "$tree/.flipaa-stamp")" != "$stamp" ]; then
	say "extracting povray $pkg_version-$deb_revision into $tree"
	rm -rf "$tree"
	mkdir -p "$out"
	dpkg-source -x "$srccache/$dsc" "$tree" >"$out/extract.log" 2>&1 ||
		{ cat "$out/extract.log" >&2; die "dpkg-source -x failed"; }
	rm -f "$out/$orig"   # dpkg-source leaves a copy of the tarball beside the tree
	for p in $patches; do
		say "applying $p"
		patch -d "$tree" -p1 --forward --batch --no-backup-if-mismatch -i "$patchdir/$p" >/dev/null ||
			die "patch $p does not apply"
	done
	fresh_tree=yes
else
	fresh_tree=no
fi

# libflipaa: header and static library at a fixed place inside the tree
lib=$builddir/src/.libs/libflipaa.a
header=$srcdir/src/flipaa.h
if [ -n "$sanitize" ]; then
	# the instrumented build compiles libflipaa itself, with the same
	# sanitizer; per-file ISA flags as in src/local.am
	lib=$out/libflipaa/libflipaa.a
	mkdir -p "$out/libflipaa"
	cflags="-std=c11 -ffp-contract=off -fno-fast-math -Wall -Wextra -DFLIPAA_HAVE_X86=1 $configure_cxxflags"
	objs=
	# the portable files as src/local.am lists them, then the ISA ones
	portable=$(sed -n '/^FLIPAA_PORTABLE_SOURCES *=/,/[^\\]$/s|.*src/\([a-z_0-9]*\)\.c.*|\1|p' "$srcdir/src/local.am")
	[ -n "$portable" ] || die "no FLIPAA_PORTABLE_SOURCES in src/local.am"
	for f in $portable kernels_sse2 kernels_sse41; do
		case $f in
			kernels_sse2) isa=-msse2 ;;
			kernels_sse41) isa=-msse4.1 ;;
			*) isa= ;;
		esac
		# shellcheck disable=SC2086
		gcc $cflags $isa -c "$srcdir/src/$f.c" -o "$out/libflipaa/$f.o" ||
			die "compiling src/$f.c with -fsanitize=$sanitize failed"
		objs="$objs $out/libflipaa/$f.o"
	done
	rm -f "$lib.new"
	# shellcheck disable=SC2086
	ar rcs "$lib.new" $objs && mv "$lib.new" "$lib"
fi
[ -f "$lib" ] || die "$lib not found: build libflipaa first (make)"
mkdir -p "$tree/flipaa/include" "$tree/flipaa/lib"
if ! cmp -s "$header" "$tree/flipaa/include/flipaa.h"; then
	cp "$header" "$tree/flipaa/include/flipaa.h"
fi
if ! cmp -s "$lib" "$tree/flipaa/lib/libflipaa.a"; then
	cp "$lib" "$tree/flipaa/lib/libflipaa.a"
	rm -f "$tree/unix/povray"   # make does not know the binary depends on it
fi

if command -v ccache >/dev/null 2>&1; then
	cxx="ccache g++"
	mkdir -p "$ccache_dir"
	CCACHE_DIR=$ccache_dir
	CCACHE_BASEDIR=$tree
	CCACHE_NOHASHDIR=1
	export CCACHE_DIR CCACHE_BASEDIR CCACHE_NOHASHDIR
else
	cxx=g++
fi

if [ "$fresh_tree" = yes ] || [ ! -f "$tree/Makefile" ]; then
	say "prebuild.sh"
	(cd "$tree/unix" && ./prebuild.sh) >"$out/prebuild.log" 2>&1 ||
		{ tail -n 30 "$out/prebuild.log" >&2; die "prebuild.sh failed"; }
	# configure's results are cached outside the clone, keyed by everything
	# they depend on: this script, the patches, the installed build
	# dependencies and the compiler (a stale cache is simply not found)
	config_key=$( {
		echo "$stamp $cxx"
		# shellcheck disable=SC2086
		dpkg-query -W $deps 2>/dev/null || true
		g++ --version 2>/dev/null | head -n 1
	} | sha256sum | cut -d' ' -f1)
	config_cache=$cache/configure/$config_key.cache
	mkdir -p "$cache/configure"
	run_configure() {
		# shellcheck disable=SC2086
		(cd "$tree" && ./configure $configure_args --cache-file="$1" CXX="$cxx" \
			CXXFLAGS="$configure_cxxflags" LDFLAGS="$configure_ldflags" \
			COMPILED_BY="$compiled_by") >"$out/configure.log" 2>&1
	}
	say "configure"
	if ! run_configure "$config_cache"; then
		rm -f "$config_cache"
		say "configure failed with the cached results, once more without them"
		run_configure /dev/null ||
			{ tail -n 30 "$out/configure.log" >&2; die "configure failed (see $out/configure.log)"; }
	fi
	echo "$stamp" >"$tree/.flipaa-stamp"
fi

# ---------------------------------------------------------------------------
# 4. make
# ---------------------------------------------------------------------------
say "make -j$jobs"
make -C "$tree" -j"$jobs" >"$out/make.log" 2>&1 ||
	{ grep -E 'error|Error' "$out/make.log" | head -n 40 >&2; die "make failed (see $out/make.log)"; }

# ---------------------------------------------------------------------------
# 5. wrapper: run from the tree, with Debian's include files, never reading
#    the tree's generated ./povray.ini or a user's INI file
# ---------------------------------------------------------------------------
mkdir -p "$out/bin" "$out/etc"
cat >"$out/etc/povray.ini" <<'EOF'
; INI file of the flipaa build of POV-Ray (build/povray/bin/povray)
Library_Path=/usr/share/povray-3.7/include
EOF
cat >"$out/bin/povray" <<'EOF'
#!/bin/sh
# Runs the flipaa build of POV-Ray from its build tree (generated by
# patches/build-povray.sh).  POVINI defaults to the tree's own INI file,
# which adds Debian's include files to the library path.
here=$(cd "$(dirname "$0")" && pwd)
POVINI=${POVINI:-$here/../etc/povray.ini}
export POVINI
exec "$here/../povray-3.7.0.10/unix/povray" "$@"
EOF
chmod +x "$out/bin/povray"
# povray-farm and its reduce tool beside the wrapper, where povray-farm
# looks for them
cp "$srcdir/farm/povray-farm" "$out/bin/povray-farm"
chmod +x "$out/bin/povray-farm"
if [ -x "$builddir/src/flipaa-stats" ]; then
	cp "$builddir/src/flipaa-stats" "$out/bin/flipaa-stats"
fi

say "done: $out/bin/povray"
