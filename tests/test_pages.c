/*
 * test_pages.c - daq_pages_release (daq/pages.c), which tankd calls once
 * start-up is over: the resident pages of a clean read-only private file
 * mapping leave the resident set and read back as the file's bytes; a
 * mapping with a page copied on write (as the dynamic linker's RELRO
 * pages are: written, then made read-only) and a writable one keep every
 * page, so nothing the process wrote is lost.  Each case maps a file of
 * its own (16 pages of a known pattern) and reads the mapping's Rss from
 * /proc/self/smaps, the figure the kernel keeps, before and after.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "daq/pages.h"

#define NPAGES 16

static size_t page_bytes;

/* The Rss (kB) of the mapping that starts at addr, from /proc/self/smaps; -1 if none. */
static long
rss_kb_of(const void *addr)
{
	char line[4352];
	unsigned long lo, hi, kb;
	long rss = -1;
	int in = 0;
	FILE *f = fopen("/proc/self/smaps", "r");

	assert_non_null(f);
	while (fgets(line, sizeof line, f) != NULL) {
		if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2 && strchr(line, '-') != NULL &&
		    strchr(line, '-') < strchr(line, ' ')) {
			in = lo == (unsigned long)addr;
			continue;
		}
		if (in && sscanf(line, "Rss: %lu kB", &kb) == 1) {
			rss = (long)kb;
			break;
		}
	}
	fclose(f);
	return rss;
}

/* byte i of the test file */
static unsigned char
pattern(size_t i)
{
	return (unsigned char)(i * 7u + i / 4096u);
}

/* A file of NPAGES pages of pattern(), mapped with prot and flags; its size in *len. */
static unsigned char *
map_test_file(int prot, int flags, size_t *len)
{
	char path[] = "/tmp/test_pages.XXXXXX";
	unsigned char *buf, *m;
	size_t i;
	int fd;

	*len = NPAGES * page_bytes;
	assert_non_null(buf = malloc(*len));
	for (i = 0; i < *len; i++)
		buf[i] = pattern(i);
	assert_true((fd = mkstemp(path)) >= 0);
	unlink(path);
	assert_true(write(fd, buf, *len) == (ssize_t)*len);
	free(buf);
	m = mmap(NULL, *len, prot, flags, fd, 0);
	assert_true(m != MAP_FAILED);
	close(fd);
	return m;
}

/* read every byte; 1 if each is the file's */
static int
reads_as_file(const volatile unsigned char *m, size_t len)
{
	size_t i;
	int ok = 1;

	for (i = 0; i < len; i++)
		ok &= m[i] == pattern(i);
	return ok;
}

static void
clean_mapping_released(void **state)
{
	size_t len;
	unsigned char *m = map_test_file(PROT_READ, MAP_PRIVATE, &len);
	long kb = (long)(len / 1024), got;

	assert_true(reads_as_file(m, len));
	assert_int_equal(rss_kb_of(m), kb);
	got = daq_pages_release();
	/* at least this mapping's; the test program's own text and libraries too */
	assert_true(got >= kb);
	assert_int_equal(rss_kb_of(m), 0);
	/* mapped again from the file on the next touch */
	assert_true(reads_as_file(m, len));
	assert_int_equal(rss_kb_of(m), kb);
	munmap(m, len);
}

static void
copied_page_kept(void **state)
{
	size_t len;
	unsigned char *m = map_test_file(PROT_READ | PROT_WRITE, MAP_PRIVATE, &len);
	long kb = (long)(len / 1024);

	assert_true(reads_as_file(m, len));
	/* as the linker does with RELRO: write, then take write permission away */
	m[page_bytes + 1] = (unsigned char)~pattern(page_bytes + 1);
	assert_int_equal(mprotect(m, len, PROT_READ), 0);
	assert_true(daq_pages_release() >= 0);
	assert_int_equal(m[page_bytes + 1], (unsigned char)~pattern(page_bytes + 1));
	assert_int_equal(rss_kb_of(m), kb);
	munmap(m, len);
}

static void
writable_mapping_kept(void **state)
{
	size_t len;
	unsigned char *m = map_test_file(PROT_READ | PROT_WRITE, MAP_PRIVATE, &len);
	long kb = (long)(len / 1024);

	/* read, not written: nothing copied yet, but a write may come at any time */
	assert_true(reads_as_file(m, len));
	assert_true(daq_pages_release() >= 0);
	assert_int_equal(rss_kb_of(m), kb);
	munmap(m, len);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(clean_mapping_released),
		cmocka_unit_test(copied_page_kept),
		cmocka_unit_test(writable_mapping_kept),
	};

	page_bytes = (size_t)sysconf(_SC_PAGESIZE);
	return cmocka_run_group_tests(tests, NULL, NULL);
}
