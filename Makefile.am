# Top-level Makefile.am.  Each part of the project keeps its rules in a
# fragment beside its files; this file only sets up the shared variables.
ACLOCAL_AMFLAGS = -I m4

lib_LTLIBRARIES =
noinst_LTLIBRARIES =
bin_PROGRAMS =
noinst_PROGRAMS =
check_PROGRAMS =
dist_check_SCRIPTS =
TESTS =
XFAIL_TESTS =
EXTRA_DIST = README HACKING LICENSE
CLEANFILES =
PHONY_TARGETS =

# The two POV-Ray binaries, under these names everywhere (make variables,
# the environment of every test and target, the scripts' defaults):
# POVRAY_STOCK is Debian's (found by configure), POVRAY_PATCHED the one
# `make povray` builds (patches/povray.am).  Override either on the make
# command line.
POVRAY_PATCHED = $(abs_top_builddir)/build/povray/bin/povray
export POVRAY_STOCK POVRAY_PATCHED

# make check: exit 0 pass, 77 skip, 99 hard error (automake parallel driver)
TESTS_ENVIRONMENT = \
	top_srcdir='$(top_srcdir)' top_builddir='$(top_builddir)' srcdir='$(srcdir)' \
	PYTHON3='$(PYTHON3)'

include $(srcdir)/src/local.am
include $(srcdir)/tests/unit.am
include $(srcdir)/tests/harness.am
include $(srcdir)/tests/fuzz.am
include $(srcdir)/tests/bench.am
include $(srcdir)/tests/povray.am
include $(srcdir)/tests/regress.am
include $(srcdir)/patches/povray.am
include $(srcdir)/povray-scenes/corpus.am
include $(srcdir)/farm/local.am

.PHONY: $(PHONY_TARGETS)
