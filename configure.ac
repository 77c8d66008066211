# configure.ac for flipaa - adaptive anti-aliasing for POV-Ray (+AM4)
AC_PREREQ([2.69])
AC_INIT([flipaa], [0.1.0], [], [flipaa])
AC_CONFIG_SRCDIR([src/flipaa.h])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([foreign -Wall -Wno-portability subdir-objects color-tests silent-rules parallel-tests])
AM_SILENT_RULES([yes])

# -O3 unless CFLAGS says otherwise (AC_PROG_CC's default is -g -O2): the
# refinement path is many small loops over 4 lanes, channels and samples,
# which -O3 unrolls and vectorises (the 512x512 checker driver: 12.6 % fewer
# instructions; libflipaa on checker_horizon in POV-Ray: 8 %).  Images do not
# change: FLIPAA_CFLAGS below keeps floating point in source order, and
# test_isa, the playback fields and the +AM4 baselines check the bits.
: ${CFLAGS="-g -O3"}
AC_PROG_CC
AC_PROG_CXX
AM_PROG_AR
LT_INIT
PKG_PROG_PKG_CONFIG

# libtool version info (current:revision:age) of libflipaa
AC_SUBST([FLIPAA_LT_VERSION], [0:0:0])

# Every kernel must give the same bits on every ISA: no contraction into FMA.
FLIPAA_CFLAGS="-std=c11 -ffp-contract=off -fno-fast-math -Wall -Wextra"
AC_SUBST([FLIPAA_CFLAGS])

# Per-ISA flags (BLAKE3 style: only the per-ISA files get them).
have_x86=no
case "$host_cpu" in
  x86_64|i?86) have_x86=yes ;;
esac
AM_CONDITIONAL([HAVE_X86], [test "x$have_x86" = xyes])
AS_IF([test "x$have_x86" = xyes], [FLIPAA_CFLAGS="$FLIPAA_CFLAGS -DFLIPAA_HAVE_X86=1"])

AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with AddressSanitizer and UndefinedBehaviorSanitizer])],
  [], [enable_sanitizers=no])
AS_IF([test "x$enable_sanitizers" = xyes], [
  SANITIZER_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  CFLAGS="$CFLAGS $SANITIZER_FLAGS"
  CXXFLAGS="$CXXFLAGS $SANITIZER_FLAGS"
  LDFLAGS="$LDFLAGS $SANITIZER_FLAGS"
])

# OpenImageIO for the harness (reads/writes images, computes error).
PKG_CHECK_MODULES([OIIO], [OpenImageIO], [have_oiio=yes], [have_oiio=no])
AM_CONDITIONAL([HAVE_OIIO], [test "x$have_oiio" = xyes])

# libFuzzer targets need clang.
AC_CHECK_PROGS([CLANG], [clang clang-14], [])
AM_CONDITIONAL([HAVE_CLANG], [test -n "$CLANG"])

AC_PATH_PROG([PYTHON3], [python3], [])
AC_PATH_PROG([POVRAY_STOCK], [povray], [/usr/bin/povray], [/usr/bin:$PATH])

AC_CONFIG_FILES([Makefile src/flipaa.pc])
AC_OUTPUT
