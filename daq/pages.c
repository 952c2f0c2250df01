/*
 * pages.c - hand back the clean file pages tankd's start-up mapped (see
 * pages.h for which and why that cannot change a byte).
 *
 * /proc/self/smaps is read rather than the loaded objects' program
 * headers because it says what matters for each mapping as it is now:
 * whether any of its pages is anonymous (a copy made by a write: RELRO,
 * a text relocation, a debugger's breakpoint), which MADV_DONTNEED would
 * replace with the file's bytes.  Only a mapping without write permission
 * is taken, so no page of it can become anonymous between the read and
 * the madvise.
 */
#include "daq/pages.h"

#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>

long
daq_pages_release(void)
{
	char line[PATH_MAX + 256], perm[8];
	unsigned long lo = 0, hi = 0, a, b, kb, rss_kb = 0;
	long released_kb = 0;
	int cand = 0, whole = 1, pos, part;
	FILE *f;

	if ((f = fopen("/proc/self/smaps", "r")) == NULL)
		return -1;
	while (fgets(line, sizeof line, f) != NULL) {
		/* the rest of a line longer than the buffer (a long path) is no line */
		part = !whole;
		whole = strchr(line, '\n') != NULL;
		if (part)
			continue;
		pos = -1;
		if (sscanf(line, "%lx-%lx %7s %*s %*s %*s %n", &a, &b, perm, &pos) == 3 &&
		    pos > 0) {
			lo = a;
			hi = b;
			rss_kb = 0;
			cand = strlen(perm) == 4 && perm[1] != 'w' && perm[3] == 'p' &&
			    line[pos] == '/';
			continue;
		}
		if (cand && sscanf(line, "Rss: %lu kB", &kb) == 1) {
			rss_kb = kb;
			continue;
		}
		/* Anonymous comes after Rss in every mapping's block */
		if (cand && sscanf(line, "Anonymous: %lu kB", &kb) == 1) {
			if (kb == 0 && rss_kb > 0 && madvise((void *)lo, hi - lo, MADV_DONTNEED) == 0)
				released_kb += (long)rss_kb;
			cand = 0;
		}
	}
	fclose(f);
	return released_kb;
}
