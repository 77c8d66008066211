#!/bin/sh
# tests/bootstrap-debian.sh - install what flipaa needs on Debian bookworm
# and configure + build the kernel and harness in the source tree.
#
#   tests/bootstrap-debian.sh            install (as root, or through sudo)
#                                        then autoreconf, configure, make
#   tests/bootstrap-debian.sh --deps     only install packages
#
# The patched POV-Ray is built later by `make povray` (patches/build-povray.sh
# installs its own build dependencies).
set -eu

PACKAGES="build-essential autoconf automake libtool pkg-config \
  libopenimageio-dev openimageio-tools python3-openimageio python3-numpy \
  python3-matplotlib ccache clang valgrind curl dpkg-dev \
  povray povray-includes povray-examples parallel"

here=$(cd "$(dirname "$0")/.." && pwd)

missing=""
for p in $PACKAGES; do
	dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
	echo "bootstrap: installing:$missing"
	if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
	$SUDO apt-get update -qq
	DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
else
	echo "bootstrap: all packages present"
fi

[ "${1:-}" = --deps ] && exit 0

cd "$here"
if [ ! -x configure ] || [ configure.ac -nt configure ]; then
	autoreconf -fi
fi
if [ ! -f Makefile ] || [ config.status -ot configure ]; then
	./configure
fi
make -j"$(nproc 2>/dev/null || echo 2)"
