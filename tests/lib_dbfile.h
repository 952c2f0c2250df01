/*
 * tests/lib_dbfile.h - a test database removed with the -wal and -shm
 * SQLite keeps beside it, the one way every test and fuzz harness does it
 * (test_db, test_report_session, test_report_checks, fuzz_rows,
 * fuzz_blocks each wrote the same three unlinks).  Needs no cmocka, so the
 * fuzz harnesses take it too.
 */
#ifndef TOWTANK_TESTS_LIB_DBFILE_H
#define TOWTANK_TESTS_LIB_DBFILE_H

#include <limits.h>
#include <stdio.h>
#include <unistd.h>

/* path, path-wal and path-shm unlinked; a missing one is no error. */
static inline void
test_db_files_remove(const char *path)
{
	char p[PATH_MAX + 8];

	unlink(path);
	snprintf(p, sizeof p, "%s-wal", path);
	unlink(p);
	snprintf(p, sizeof p, "%s-shm", path);
	unlink(p);
}

#endif
