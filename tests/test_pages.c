/*
 * test_pages.c - daq_pages_release (daq/pages.c), which tankd calls once
 * start-up is over: the resident pages of a clean read-only private file
 * mapping leave the resident set and read back as the file's bytes; a
 * mapping with a page copied on write (as the dynamic linker's RELRO
 * pages are: written, then made read-only) and a writable one keep every
 * page, so nothing the process wrote is lost; so does one whose copy is
 * swapped out (smaps counts it under Swap, not Anonymous), given as a
 * text of the kernel's form as the machine may have no swap.  Each case
 * maps a file of its own (16 pages of a known pattern) and reads the
 * mapping's Rss from /proc/self/smaps, the figure the kernel keeps,
 * before and after.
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

/*
 * One mapping's block as the kernel writes it (fs/proc/task_mmu.c, the
 * order of Linux 6.x), for [m, m + len) read-only and private from a file,
 * with the Anonymous and Swap given; a negative one is left out.
 */
static void
smaps_block_put(FILE *f, const unsigned char *m, size_t len, long rss_kb, long anon_kb,
    long swap_kb)
{
	fprintf(f, "%lx-%lx r--p 00000000 fe:00 12345                      /tmp/test_pages.X\n",
	    (unsigned long)m, (unsigned long)(m + len));
	fprintf(f, "Size:   %8zu kB\nKernelPageSize:        4 kB\nMMUPageSize:           4 kB\n",
	    len / 1024);
	fprintf(f, "Rss:    %8ld kB\nPss:    %8ld kB\nPss_Dirty:             0 kB\n", rss_kb,
	    rss_kb);
	fprintf(f, "Shared_Clean:          0 kB\nShared_Dirty:          0 kB\n"
	    "Private_Clean:         0 kB\nPrivate_Dirty:         0 kB\n"
	    "Referenced:    %8ld kB\n", rss_kb);
	if (anon_kb >= 0)
		fprintf(f, "Anonymous:     %8ld kB\n", anon_kb);
	fprintf(f, "KSM:                   0 kB\nLazyFree:              0 kB\n"
	    "AnonHugePages:         0 kB\nShmemPmdMapped:        0 kB\n"
	    "FilePmdMapped:         0 kB\nShared_Hugetlb:        0 kB\n"
	    "Private_Hugetlb:       0 kB\n");
	if (swap_kb >= 0)
		fprintf(f, "Swap:          %8ld kB\nSwapPss:       %8ld kB\n", swap_kb, swap_kb);
	fprintf(f, "Locked:                0 kB\nTHPeligible:           0\nVmFlags: rd mr mw me \n");
}

/*
 * A page copied on write and then swapped out is no longer counted under
 * Anonymous (only resident pages are) but under Swap, which comes after
 * it; MADV_DONTNEED would drop the swap entry and the page would read as
 * the file's again.  The machine may have no swap, so the kernel's text is
 * written here, over a mapping whose copy is resident (what the madvise
 * would lose is the same): the copy is kept with Swap 4 kB, and with no
 * Swap line at all, while a clean mapping in the same text is released.
 */
static void
swapped_copy_kept(void **state)
{
	size_t len, cap = 0;
	unsigned char *m = map_test_file(PROT_READ | PROT_WRITE, MAP_PRIVATE, &len);
	unsigned char *c = map_test_file(PROT_READ, MAP_PRIVATE, &len);
	long kb = (long)(len / 1024);
	char *text = NULL;
	FILE *f;
	int i;

	assert_true(reads_as_file(m, len));
	m[page_bytes + 1] = (unsigned char)~pattern(page_bytes + 1);
	assert_int_equal(mprotect(m, len, PROT_READ), 0);
	for (i = 0; i < 2; i++) {
		assert_true(reads_as_file(c, len));
		assert_non_null(f = open_memstream(&text, &cap));
		/* the copy swapped out: Anonymous 0, Swap one page; then with Swap left out */
		smaps_block_put(f, m, len, kb - 4, 0, i == 0 ? 4 : -1);
		smaps_block_put(f, c, len, kb, 0, 0);
		assert_int_equal(fclose(f), 0);
		assert_non_null(f = fmemopen(text, strlen(text), "r"));
		assert_int_equal(daq_pages_release_smaps(f), kb);
		fclose(f);
		free(text);
		text = NULL;
		assert_int_equal(m[page_bytes + 1], (unsigned char)~pattern(page_bytes + 1));
		assert_int_equal(rss_kb_of(m), kb);
		assert_int_equal(rss_kb_of(c), 0);
	}
	munmap(m, len);
	munmap(c, len);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(clean_mapping_released),
		cmocka_unit_test(copied_page_kept),
		cmocka_unit_test(writable_mapping_kept),
		cmocka_unit_test(swapped_copy_kept),
	};

	page_bytes = (size_t)sysconf(_SC_PAGESIZE);
	return cmocka_run_group_tests(tests, NULL, NULL);
}
