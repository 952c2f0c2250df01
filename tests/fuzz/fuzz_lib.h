/*
 * tests/fuzz/fuzz_lib.h - what more than one harness reads from its input
 * the same way: an unsigned integer of n little-endian bytes (a block's
 * first scan and count in fuzz_blocks, a stored value's bits in
 * fuzz_rows), so that the input's bytes map to values without regard to
 * the machine's byte order and a reproducer means the same everywhere.
 */
#ifndef TOWTANK_TESTS_FUZZ_LIB_H
#define TOWTANK_TESTS_FUZZ_LIB_H

#include <stdint.h>

/* p[0..n-1] as a little-endian integer (n at most 8). */
static inline uint64_t
fuzz_le(const uint8_t *p, int n)
{
	uint64_t v = 0;
	int i;

	for (i = n - 1; i >= 0; i--)
		v = v << 8 | p[i];
	return v;
}

#endif
