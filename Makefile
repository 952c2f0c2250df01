# towtank - one Makefile for the whole tree.
#
# Each top-level module directory (common, model, db, calib, daq, report)
# becomes a static library under $(BUILD)/ from every .c file in it; cli/
# becomes bin/tank and daq/tankd_main.c becomes bin/tankd.  New source files
# need no edit here.  Tests are tests/test_*.c (cmocka programs, one binary
# each; an optional tests/test_NAME.ldflags adds link flags such as
# -Wl,--wrap=...) and tests/t_*.sh (shell tests driving the binaries).
#
# Before the first build scripts/deps makes sure the Debian packages are
# there, so a fresh Debian 12 machine needs nothing but `make`.

include config.mk

.DEFAULT_GOAL := all

ifneq ($(SANITIZE),)
# ThreadSanitizer's tree is its own: it cannot be combined with
# AddressSanitizer, and one shared tree was rebuilt whole at each switch.
BUILD = build/sanitize$(if $(findstring thread,$(SANITIZE)),-thread)
BIN = $(BUILD)/bin
SANFLAGS = -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
else
BUILD = build
BIN = bin
SANFLAGS =
endif

GITVER := $(shell git describe --always --dirty 2>/dev/null || echo unknown)

# The package flags come from pkg-config, which only answers once
# scripts/deps has run: build/pkg.mk is made by running it, and make
# restarts itself after making an included file.  A lone `make clean`
# needs no flags; `make clean all` does (its link would lack every
# library), and runs its goals one after the other: in parallel, clean
# would remove the tree the build is writing.
ifneq ($(filter-out clean,$(or $(MAKECMDGOALS),all)),)
include build/pkg.mk
endif
ifneq ($(filter clean,$(MAKECMDGOALS)),)
.NOTPARALLEL:
endif
build/pkg.mk: scripts/deps config.mk
	@scripts/deps
	@mkdir -p build
	@{ echo "PKG_CFLAGS := $$(pkg-config --cflags $(PKGS))"; \
	  echo "PKG_LIBS := $$(pkg-config --libs $(PKGS))"; \
	  echo "TEST_CFLAGS := $$(pkg-config --cflags $(TEST_PKGS))"; \
	  echo "TEST_LIBS := $$(pkg-config --libs $(TEST_PKGS))"; } > $@.tmp
	@mv $@.tmp $@

CPPFLAGS += -I. -DTOWTANK_VERSION='"$(VERSION)"' -DTOWTANK_GIT='"$(GITVER)"' \
	-DTOWTANK_SHAREDIR='"$(SHAREDIR)"'
ALL_CFLAGS = $(CSTD) $(ARCH_CFLAGS) $(OPT) $(CWARN) $(SANFLAGS) $(PKG_CFLAGS) $(CFLAGS)
ALL_LDFLAGS = $(SANFLAGS) $(LDFLAGS)
LDLIBS_ALL = $(PKG_LIBS) -lpthread -lm

MODULES = common model db calib daq report
# Link order matters for static libraries; a group lets modules call each
# other without hand-ordering.
MODLIBS = $(foreach m,$(MODULES),$(BUILD)/libtow$(m).a)
LINKLIBS = -Wl,--start-group $(MODLIBS) -Wl,--end-group
TANKD_LIBS = $(if $(TANKD_GSL),$(TANKD_GSL) $(filter-out -lgsl -lgslcblas,$(LDLIBS_ALL)),$(LDLIBS_ALL))

mod_srcs = $(filter-out %_main.c,$(wildcard $(1)/*.c))
mod_objs = $(patsubst %.c,$(BUILD)/%.o,$(call mod_srcs,$(1)))

CLI_SRCS = $(wildcard cli/*.c)
CLI_OBJS = $(patsubst %.c,$(BUILD)/%.o,$(CLI_SRCS))
TANKD_OBJS = $(BUILD)/daq/tankd_main.o

TEST_SRCS = $(wildcard tests/test_*.c)
TEST_BINS = $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRCS))
TEST_HELPERS = $(patsubst %.c,$(BUILD)/%.o,$(wildcard tests/helper_*.c))

# Every libFuzzer harness is also built as a plain program that replays
# its seed corpus and crash reproducers (see tests/fuzz/replay_main.c).
FUZZ_SRCS = $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_REPLAYS = $(patsubst tests/fuzz/fuzz_%.c,$(BUILD)/tests/fuzzreplay_%,$(FUZZ_SRCS))

# make bench's own programs (tests/bench/bench_*.c), linked with the same
# module libraries; make test builds them too, for tests/t_bench.sh, which
# checks what they count (never how fast).
BENCH_SRCS = $(wildcard tests/bench/bench_*.c)
BENCH_BINS = $(patsubst tests/%.c,$(BUILD)/tests/%,$(BENCH_SRCS))

STAMP = build/pkg.mk

.PHONY: all tests test demo bench bench-progs clean install uninstall deps fuzz test-kernel \
	test-valgrind test-sanitize test-tsan tsan-run check-warnings analyze
.SUFFIXES:
.SECONDARY:

all: $(BIN)/tank $(BIN)/tankd

deps: $(STAMP)

# Objects are rebuilt when the compile flags or the paths compiled in
# change (make install PREFIX=/usr after a plain make, CC=clang ...): the
# stamp holds them and is rewritten only when they differ.  The git
# revision is left out so a commit does not rebuild the whole tree.
FLAGS_STAMP = $(BUILD)/.flags
FLAGS_NOW = $(CC) $(filter-out -DTOWTANK_GIT=%,$(CPPFLAGS)) $(ALL_CFLAGS)
$(FLAGS_STAMP): FORCE
	@mkdir -p $(dir $@)
	@echo '$(FLAGS_NOW)' | cmp -s - $@ || echo '$(FLAGS_NOW)' > $@
.PHONY: FORCE
FORCE:

# Only common/version.o carries the git revision; it is rebuilt when the
# revision changes.
GIT_STAMP = $(BUILD)/.gitver
$(GIT_STAMP): FORCE
	@mkdir -p $(dir $@)
	@echo '$(GITVER)' | cmp -s - $@ || echo '$(GITVER)' > $@
$(BUILD)/common/version.o: $(GIT_STAMP)

$(BUILD)/%.o: %.c $(FLAGS_STAMP) | $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/tests/%.o: tests/%.c $(FLAGS_STAMP) | $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(TEST_CFLAGS) -MMD -MP -c -o $@ $<

define modlib_rule
$(BUILD)/libtow$(1).a: $(call mod_objs,$(1))
	@mkdir -p $$(dir $$@)
	rm -f $$@
	$$(AR) rcs $$@ $$^
endef
$(foreach m,$(MODULES),$(eval $(call modlib_rule,$(m))))

$(BIN)/tank: $(CLI_OBJS) $(MODLIBS)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) -o $@ $(CLI_OBJS) $(LINKLIBS) $(LDLIBS_ALL)

# relinked when TANKD_GSL or TANKD_LDFLAGS changes (make TANKD_GSL=)
TANKD_STAMP = $(BUILD)/.tankd-libs
$(TANKD_STAMP): FORCE
	@mkdir -p $(dir $@)
	@echo '$(TANKD_LDFLAGS) $(TANKD_LIBS)' | cmp -s - $@ || echo '$(TANKD_LDFLAGS) $(TANKD_LIBS)' > $@

$(BIN)/tankd: $(TANKD_OBJS) $(MODLIBS) $(TANKD_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) $(TANKD_LDFLAGS) -o $@ $(TANKD_OBJS) $(LINKLIBS) $(TANKD_LIBS)

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(TEST_HELPERS) $(MODLIBS)
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(TEST_HELPERS) \
		$(shell cat tests/$*.ldflags 2>/dev/null) \
		$(LINKLIBS) $(LDLIBS_ALL) $(TEST_LIBS)

$(BUILD)/tests/fuzzreplay_%: $(BUILD)/tests/fuzz/fuzz_%.o $(BUILD)/tests/fuzz/replay_main.o $(MODLIBS)
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(BUILD)/tests/fuzz/replay_main.o \
		$(LINKLIBS) $(LDLIBS_ALL)

# Build every test program without running them (CI's clang pass).
tests: all $(TEST_BINS) $(FUZZ_REPLAYS)

# The whole suite: every cmocka program and every shell test, one summary
# line at the end ("N passed, N failed"), non-zero exit on any failure.
test: all $(TEST_BINS) $(FUZZ_REPLAYS) $(BENCH_BINS)
	@BUILD=$(BUILD) BIN=$(BIN) SHARED=$(SHARED) scripts/runtests $(TEST_BINS) $(FUZZ_REPLAYS) $(wildcard tests/t_*.sh)

test-sanitize:
	$(MAKE) SANITIZE=address,undefined test

# The tests that start the pipeline's writer thread beside its reader
# (tankd, tank replay, the daq tests) and test_db's own thread, built with
# -fsanitize=thread: any ThreadSanitizer report fails the test it came from
# (scripts/runtests TSAN=1).  The shell tests are those that start tankd
# (rig_sim_tankd, rig_tankd_start, $BIN/tankd) or run tank replay, except
# t_install.sh, which tests a plain build of its own.  .ci/run runs it
# after the ASan suite: 11 to 12 minutes on two cores (README section build).
TSAN_TESTS = test_daq test_daq_sim test_comedi test_comedi_daemon test_daq_ctl test_db
TSAN_SCRIPTS = $(filter-out tests/t_install.sh,$(shell grep -l -E \
	'rig_sim_tankd|rig_tankd_start|BIN"?/tankd|tank"? replay' tests/t_*.sh))

test-tsan:
	@scripts/deps tsan
	$(MAKE) SANITIZE=thread tsan-run

tsan-run: all $(TSAN_TESTS:%=$(BUILD)/tests/%) $(BENCH_BINS)
	@TSAN=1 BUILD=$(BUILD) BIN=$(BIN) SHARED=$(SHARED) scripts/runtests $(TSAN_TESTS:%=$(BUILD)/tests/%) $(TSAN_SCRIPTS)

test-valgrind: all $(TEST_BINS) $(FUZZ_REPLAYS) $(BENCH_BINS)
	@scripts/deps valgrind
	@VALGRIND=1 BUILD=$(BUILD) BIN=$(BIN) SHARED=$(SHARED) scripts/runtests $(TEST_BINS) $(FUZZ_REPLAYS) $(wildcard tests/t_*.sh)

# Both compilers, warnings as errors, in throw-away trees.
check-warnings:
	$(MAKE) BUILD=build/gcc BIN=build/gcc/bin CC=gcc all $(TEST_BINS:$(BUILD)/%=build/gcc/%) $(BENCH_BINS:$(BUILD)/%=build/gcc/%)
	$(MAKE) BUILD=build/clang BIN=build/clang/bin CC=clang all $(TEST_BINS:$(BUILD)/%=build/clang/%) $(BENCH_BINS:$(BUILD)/%=build/clang/%)

# cppcheck (2.10, Debian 12's) over the programs and the tests: silent, or
# it fails.  Each false positive is suppressed on its line with its reason;
# no system header is read, so the machine's do not change the answer.
# gcc's -fanalyzer and clang's scan-build are not here: some twenty false
# positives each (a vector set lane by lane, util_err_set's -1 unseen from
# another file), which neither can be told of line by line (README build).
analyze:
	@scripts/deps analyze
	cppcheck -q --error-exitcode=1 --enable=warning,performance,portability --inline-suppr \
		--std=c11 -I. $(MODULES) cli tests

demo: all
	@BIN=$(BIN) scripts/demo

bench:
	@scripts/bench

# scripts/bench builds bench-progs in its optimised tree (BUILD=build/bench).
bench-progs: all $(BENCH_BINS)

$(BUILD)/tests/bench/%: $(BUILD)/tests/bench/%.o $(MODLIBS)
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(LINKLIBS) $(LDLIBS_ALL)

test-kernel: all
	@scripts/deps kernel
	@BIN=$(BIN) scripts/vmtest

fuzz:
	@scripts/deps fuzz
	@scripts/fuzz

# What make install puts under SHAREDIR, by name, so that make uninstall
# removes these and nothing else: SHAREDIR/calib is also where tankd
# (calib_dir's default) and tank calib look for a lab's own records, and
# an `rm -rf SHAREDIR` took those with it.
SHARE_FILES = tankd.conf.example \
	$(addprefix vehicles/,$(notdir $(wildcard model/vehicles/*.ini))) \
	$(addprefix calib/,$(notdir $(wildcard calib/*.cal))) \
	$(addprefix calib/points/,$(notdir $(wildcard calib/points/*.csv)))

# The manual pages live beside the code they document (cli/tank.1,
# daq/tankd.8, ...); each goes to MANDIR/manN by its suffix, its
# PREFIX/share/towtank paths made this install's (scripts/manpaths.awk).
MAN_PAGES = $(wildcard $(foreach d,cli $(MODULES),$(d)/*.[1-9]))
# their sections (1 5 8): words of make, as MANDIR may hold spaces
MAN_SECTIONS = $(patsubst .%,%,$(sort $(suffix $(MAN_PAGES))))

# A calibration record's id is its file name and a version (README,
# section calib), and a lab's own `tank calib fit --out
# SHAREDIR/calib/lc50n-2026-12-12.cal --force` makes one of a shipped id:
# make install overwrote it with the demo's, and make uninstall removed
# it.  A record or points file there that differs from the shipped one is
# kept, and each says so; a shipped record that changes gets a new id, so
# no upgrade needs to replace one.  A symlink there is the lab's (make
# install puts files): kept by both, whatever it names.  make install's
# cmp followed it and replaced a link to a copy of the shipped record by
# a file, and make uninstall's removed a link whose target was away (a
# lab's share not mounted), which make install had kept.
#
# The example's calib_dir names the records as installed under this
# PREFIX (the file says /usr/local's, the default PREFIX).  Every path is
# quoted and the value set by awk from the environment, not by sed: a
# PREFIX with a space had install -d make a directory of its second word
# in the source tree, and a '&' or '|' in it was sed's.  The
# example is written to a name of this make's own (its pid) so two
# installs at once do not install each other's.
#
# A PREFIX or SHAREDIR with a tab or a newline is refused before anything
# is installed: the manual pages name both (scripts/manpaths.awk), and
# roff has no text for either (a tab in a macro argument moves to a tab
# stop, with groff's warning; a newline ends the request).  The test is
# make's, as it expands the recipe: a newline in a value splits a recipe
# line, so the shell cannot see it.
tab := $(empty)	$(empty)
define newline


endef
#
# The directories install -d makes, from PREFIX down (PREFIX too when it
# makes it), are listed in SHAREDIR/installed-dirs (a later install adds
# to the list, never drops from it), so that make uninstall removes those
# and no directory that was there before: it left an empty PREFIX/bin and
# PREFIX/share behind, and an `rmdir PREFIX/bin` for all would take a
# /usr/local/bin the system made.  The ones kept, not empty, stay listed
# while SHAREDIR is there, so that an uninstall after the lab has moved
# its own files away removes them.  The list is a record of this
# system's make installs only: with a DESTDIR (a package's stage) none is
# written.  The stage's directories say nothing of the system the package
# is installed on, whose package manager owns the directories it makes,
# and an empty list in the package replaced, when the package was
# installed, the list of an earlier plain make install there, so that
# make uninstall left that install's directories.
# calib_keep_lab VERB,MORE: in a loop over the shipped calib/ files ($$f, as
# installed at $$dst), go on to the next one, saying so, where $$dst is the
# lab's: a symlink (install only puts files) or a file that differs.
calib_keep_lab = if [ -L "$$dst" ]; then \
		echo "make $(1): kept $$dst: a symlink, the lab's, not the shipped $$f"; continue; \
	fi; \
	if [ -e "$$dst" ] && ! cmp -s "$$f" "$$dst"; then \
		echo "make $(1): kept $$dst: it differs from the shipped $$f$(2)"; continue; \
	fi;

install: all
	$(foreach v,PREFIX SHAREDIR,$(if $(findstring $(tab),$($(v)))$(findstring $(newline),$($(v))),\
		$(error make install: $(v) holds a tab or a newline: the manual pages cannot \
		name it (roff reads a tab as a tab stop and a newline as a new line); nothing \
		was installed)))
	@mkdir -p $(BUILD)
	@made="$(BUILD)/installed-dirs.$$$$"; : > "$$made" || exit 1; \
	set -- "$(BINDIR)" "$(SHAREDIR)/vehicles" "$(SHAREDIR)/calib/points"; \
	for n in $(MAN_SECTIONS); do set -- "$$@" "$(MANDIR)/man$$n"; done; \
	[ -n "$(DESTDIR)" ] || for d in "$$@"; do \
		while [ ! -d "$(DESTDIR)$$d" ]; do \
			printf '%s\n' "$$d" >> "$$made"; up=$${d%/*}; \
			[ "$$d" != "$(PREFIX)" ] && [ -n "$$up" ] && [ "$$up" != "$$d" ] || break; \
			d=$$up; \
		done; \
	done; \
	for d in "$$@"; do set -- "$$@" "$(DESTDIR)$$d"; shift; done; \
	echo install -d "$$@"; \
	install -d "$$@" && \
	if [ -z "$(DESTDIR)" ]; then \
		{ cat "$(SHAREDIR)/installed-dirs" 2>/dev/null; cat "$$made"; } | \
			LC_ALL=C sort -u > "$$made.all" && \
		install -m 644 "$$made.all" "$(SHAREDIR)/installed-dirs"; \
	fi; \
	rc=$$?; rm -f "$$made" "$$made.all"; exit $$rc
	install -m 755 $(BIN)/tank $(BIN)/tankd "$(DESTDIR)$(BINDIR)/"
	@mkdir -p $(BUILD)
	ex="$(BUILD)/tankd.conf.example.$$$$"; \
	calib_dir="$(SHAREDIR)/calib" awk \
		'/^calib_dir = / { print "calib_dir = " ENVIRON["calib_dir"]; next } { print }' \
		daq/tankd.conf.example > "$$ex" && \
	install -m 644 "$$ex" "$(DESTDIR)$(SHAREDIR)/tankd.conf.example"; \
	rc=$$?; rm -f "$$ex"; exit $$rc
	install -m 644 model/vehicles/*.ini "$(DESTDIR)$(SHAREDIR)/vehicles/"
	@for f in calib/*.cal calib/points/*.csv; do \
		dst="$(DESTDIR)$(SHAREDIR)/$$f"; \
		$(call calib_keep_lab,install, (a record of that id made here)) \
		echo install -m 644 "$$f" "$$dst"; \
		install -m 644 "$$f" "$$dst" || exit 1; \
	done
	@pg="$(BUILD)/manpage.$$$$"; \
	for p in $(MAN_PAGES); do \
		dst="$(DESTDIR)$(MANDIR)/man$${p##*.}/$${p##*/}"; \
		echo install -m 644 "$$p" "$$dst"; \
		prefix="$(PREFIX)" sharedir="$(SHAREDIR)" awk -f scripts/manpaths.awk "$$p" > "$$pg" && \
		install -m 644 "$$pg" "$$dst" || { rm -f "$$pg"; exit 1; }; \
	done; \
	rm -f "$$pg"

uninstall:
	rm -f "$(DESTDIR)$(BINDIR)/tank" "$(DESTDIR)$(BINDIR)/tankd"
	@for f in $(SHARE_FILES); do \
		dst="$(DESTDIR)$(SHAREDIR)/$$f"; \
		case $$f in calib/*) $(call calib_keep_lab,uninstall,) ;; esac; \
		rm -f "$$dst" || exit 1; \
	done
	@for p in $(MAN_PAGES); do \
		rm -f "$(DESTDIR)$(MANDIR)/man$${p##*.}/$${p##*/}" || exit 1; \
	done
	@list="$(DESTDIR)$(SHAREDIR)/installed-dirs"; \
	made=$$(cat "$$list" 2>/dev/null); rm -f "$$list"; \
	{ printf '%s\n' "$$made"; printf '%s\n' "$(SHAREDIR)/calib/points" "$(SHAREDIR)/calib" \
		"$(SHAREDIR)/vehicles" "$(SHAREDIR)"; } | LC_ALL=C sort -ru | \
	{ kept=; while IFS= read -r d; do \
		dir="$(DESTDIR)$$d"; \
		[ -n "$$d" ] && [ -d "$$dir" ] || continue; \
		rmdir "$$dir" 2>/dev/null && continue; \
		kept=$$(printf '%s\n%s' "$$kept" "$$d"); \
		[ -z "$$(find "$$dir" -mindepth 1 -maxdepth 1 ! -type d -print)" ] || \
			echo "make uninstall: kept $$dir: it holds files make install did not put there"; \
	done; \
	[ -n "$(DESTDIR)" ] || [ ! -d "$(SHAREDIR)" ] || \
		printf '%s\n' "$$kept" | grep -v '^$$' | LC_ALL=C sort > "$$list"; }

clean:
	rm -rf build bin out

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
