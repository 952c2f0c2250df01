/*
 * pages.c - hand back the clean file pages tankd's start-up mapped (see
 * pages.h for which and why that cannot change a byte).
 *
 * /proc/self/smaps is read rather than the loaded objects' program
 * headers because it says what matters for each mapping as it is now:
 * whether any of its pages is anonymous (a copy made by a write: RELRO,
 * a text relocation, a debugger's breakpoint), which MADV_DONTNEED would
 * replace with the file's bytes.  Such a copy is counted under Anonymous
 * while it is resident and under Swap once it is swapped out (and the
 * madvise would drop the swap entry just the same), so a mapping is
 * decided at the end of its block, when both have been read, whatever
 * their order; a block without either is kept.  Only a mapping without
 * write permission is taken, so no page of it can become anonymous
 * between the read and the madvise.
 */
#include "daq/pages.h"

#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>

/* one mapping's block of smaps, as far as it has been read */
struct pages_block {
	unsigned long lo, hi, rss_kb, anon_kb, swap_kb;
	int cand, anon_seen, swap_seen;
};

/* The kB released from the mapping of b: its Rss, or 0 when it is kept. */
static long
pages_block_release(const struct pages_block *b)
{
	if (!b->cand || !b->anon_seen || !b->swap_seen || b->anon_kb != 0 ||
	    b->swap_kb != 0 || b->rss_kb == 0)
		return 0;
	if (madvise((void *)b->lo, b->hi - b->lo, MADV_DONTNEED) != 0)
		return 0;
	return (long)b->rss_kb;
}

long
daq_pages_release_smaps(FILE *smaps)
{
	char line[PATH_MAX + 256], perm[8];
	struct pages_block b;
	unsigned long lo, hi, kb;
	long released_kb = 0;
	int whole = 1, pos, part;

	memset(&b, 0, sizeof b);
	while (fgets(line, sizeof line, smaps) != NULL) {
		/* the rest of a line longer than the buffer (a long path) is no line */
		part = !whole;
		whole = strchr(line, '\n') != NULL;
		if (part)
			continue;
		pos = -1;
		if (sscanf(line, "%lx-%lx %7s %*s %*s %*s %n", &lo, &hi, perm, &pos) == 3 &&
		    pos > 0) {
			released_kb += pages_block_release(&b);
			memset(&b, 0, sizeof b);
			b.lo = lo;
			b.hi = hi;
			b.cand = strlen(perm) == 4 && perm[1] != 'w' && perm[3] == 'p' &&
			    line[pos] == '/';
		} else if (sscanf(line, "Rss: %lu kB", &kb) == 1) {
			b.rss_kb = kb;
		} else if (sscanf(line, "Anonymous: %lu kB", &kb) == 1) {
			b.anon_kb = kb;
			b.anon_seen = 1;
		} else if (sscanf(line, "Swap: %lu kB", &kb) == 1) {
			b.swap_kb = kb;
			b.swap_seen = 1;
		}
	}
	return released_kb + pages_block_release(&b);
}

long
daq_pages_release(void)
{
	FILE *f;
	long released_kb;

	if ((f = fopen("/proc/self/smaps", "r")) == NULL)
		return -1;
	released_kb = daq_pages_release_smaps(f);
	fclose(f);
	return released_kb;
}
