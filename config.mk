# towtank build options.  Override any of these on the command line
# (make CC=clang, make SANITIZE=address,undefined, make PREFIX=/usr).

VERSION = 0.1.0
# The manual pages' date, in each page's .TH line beside VERSION
# (tests/t_man.sh checks that every page says both).
MAN_DATE = 2026-12-14

# Where `make install` puts things.  DESTDIR is prepended for staging.
PREFIX = /usr/local
BINDIR = $(PREFIX)/bin
SHAREDIR = $(PREFIX)/share/towtank
MANDIR = $(PREFIX)/share/man
DESTDIR =

CC = cc
# -O2 with debug info: the model's sweep benchmarks and the daemon's
# real-time path are measured on this same build.
OPT = -O2 -g
CWARN = -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
	-Wformat=2 -Wvla -Wno-unused-parameter
# _FILE_OFFSET_BITS and _TIME_BITS: a 64-bit off_t and time_t on a 32-bit
# target too (glibc 2.34 on; no-ops on a 64-bit one).  With 32 bits stat()
# of a database past 2 GiB (22 minutes of 16 channels at 50 kHz) failed
# with EOVERFLOW and tank refused it, and no time past 2038-01-19 could be
# read, written or even taken from the clock (tests/t_db_large.sh,
# test_util's test_utc_past_2038; scripts/foreign-arch i386).  No library
# towtank links passes an off_t or a time_t in its interface.
CSTD = -std=c17 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -D_FILE_OFFSET_BITS=64 -D_TIME_BITS=64
# 32-bit x86 (Debian's i386, i686 without SSE2 by default) computes in
# the x87's 80-bit registers: the model's panel sums (model/groundeffect_
# sums.h, vectors of doubles) did not build ("conversion of scalar 'long
# double' to vector"), and every double rounded twice would make the
# model's and the reduction's digits that machine's own.  With SSE2 doubles
# are IEEE doubles as on x86_64, the same bits (scripts/foreign-arch
# i386).  Empty on any other target; a processor without SSE2 (before
# the Pentium 4) cannot run the result.
ARCH_CFLAGS := $(if $(filter i386 i486 i586 i686,$(firstword $(subst -, ,$(shell $(CC) -dumpmachine)))),-msse2 -mfpmath=sse)

# Comma-separated sanitizer list (address,undefined).  Objects and binaries
# go to a separate tree so sanitized and plain builds never mix.
SANITIZE =

# The Debian packages behind these are installed by scripts/deps.
PKGS = gsl sqlite3 inih comedilib zlib
TEST_PKGS = cmocka

# tankd takes GSL from its static library, so only the objects of the root
# solver it calls come in: the shared library costs the daemon about 0.9 MB
# of resident symbol tables, relocations and data for those ten functions
# (make bench, tankd_rss_mb).  Empty: link GSL shared, like the other
# programs.
TANKD_GSL = -Wl,-Bstatic -lgsl -lgslcblas -Wl,-Bdynamic

# tankd's symbols are all bound at start-up (-z now), so that once its
# start-up pages are released (daq/pages.h) no first call of a library
# function during a run goes through the dynamic linker's lookup, which
# touched every library's symbol hash tables and the linker's own code
# again (0.35 MB of tankd_rss_mb at 16 x 50 kHz: README section daq).
TANKD_LDFLAGS = -Wl,-z,now

# Where the read-only shared references live (tests only; programs never
# need them).
SHARED = ../shared
