/*
 * pages.h - hand back the clean file pages tankd's start-up mapped.
 *
 * Start-up touches code and tables it does not run again: the dynamic
 * linker relocating every library (libc's and libm's IFUNC resolvers run
 * for each of their functions, and the kernel maps 64 KiB of the file
 * around every page a fault touches), the configuration and calibration
 * parsers, SQLite's schema checks.  Those pages stay in the process's
 * resident set for its life.  daq_pages_release drops them from this
 * process's page tables (madvise MADV_DONTNEED) where that cannot change
 * a byte: private file mappings without write permission and without
 * anonymous (copied-on-write) pages, resident or swapped out, whose
 * every page is the file's.  A page used again is mapped again from the
 * page cache on its next touch (a minor fault), exactly as after the
 * kernel reclaims a clean page, which it may do to any of them at any
 * time.  Writable mappings, RELRO (written by the linker, then made
 * read-only: anonymous pages), shared and anonymous mappings are left as
 * they are.
 */
#ifndef TOWTANK_DAQ_PAGES_H
#define TOWTANK_DAQ_PAGES_H

#include <stdio.h>

/*
 * Drop the resident pages of every clean read-only private file mapping
 * of this process.  Returns the kB that were resident in them (what the
 * release took from VmRSS, before any touch maps some back), or -1 with
 * fopen's errno when /proc/self/smaps cannot be read (nothing is
 * released then).
 */
long daq_pages_release(void);

/*
 * The same from a text in the form of /proc/self/smaps (its blocks name
 * mappings of this process): what daq_pages_release does with the
 * kernel's, and the tests with one of their own.  Returns the kB released.
 */
long daq_pages_release_smaps(FILE *smaps);

#endif
