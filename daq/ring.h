/*
 * ring.h - the bounded buffer between acquisition and the writer thread.
 *
 * One producer (the acquisition loop) and one consumer (the writer).  The
 * producer never waits: when the ring is full, a data push fails at once
 * and the caller counts the scans as lost (an overrun event), which is
 * the whole point of the buffer: acquisition must not wait on storage.
 * Slots hold either a chunk of scans (in preallocated storage, so the
 * steady state allocates nothing; 2 bytes a count for boards of 16 bits,
 * which halves the largest allocation of tankd, else 4) or an operation
 * (session, run open/close, event) in stream order.  A few slots are kept
 * for operations only, so a run can always be closed and an overrun
 * always recorded even when data fill the ring.
 *
 * The lock is held only to move indices, never during I/O.
 */
#ifndef TOWTANK_DAQ_RING_H
#define TOWTANK_DAQ_RING_H

#include <stddef.h>
#include <stdint.h>

struct daq_ring;

enum daq_item_kind { DAQ_ITEM_DATA = 1, DAQ_ITEM_OP = 2 };

struct daq_item {
	enum daq_item_kind kind;
	uint32_t token;		/* run the data belong to */
	int64_t first_scan;	/* run-relative index of the first scan */
	uint32_t nscans;
	const void *samples;	/* nscans * nchan counts of daq_ring_elem() bytes, in the slot (DATA) */
	void *op;		/* the operation, owned by the consumer once popped (OP) */
};

/*
 * slots in all, reserve of them for operations, chunk_scans * nchan counts
 * a data slot, each of elem_bytes (2: uint16_t, 4: uint32_t); storage is
 * allocated for slots - reserve chunks only, as no more can hold data.
 */
int daq_ring_new(size_t slots, size_t reserve, size_t chunk_scans, int nchan, int elem_bytes,
    struct daq_ring **out);
void daq_ring_free(struct daq_ring *r);
size_t daq_ring_chunk_scans(const struct daq_ring *r);
int daq_ring_elem(const struct daq_ring *r);

/*
 * Producer: stage the next data slot and return its storage, or NULL when
 * only the reserve is left or a slot is staged already.  The staged slot
 * is taken (counted busy for daq_ring_op_push) until daq_ring_data_push
 * publishes it, so operations queued while a chunk is being filled can
 * never take the slot the chunk will need.
 */
void *daq_ring_data_slot(struct daq_ring *r);
/*
 * Publish the slot staged by daq_ring_data_slot; -1 (nothing published)
 * when none is staged.  Operations queued in between go ahead of the
 * chunk, and the storage handed out stays the chunk's.
 */
int daq_ring_data_push(struct daq_ring *r, uint32_t token, int64_t first_scan, uint32_t nscans);
/*
 * Queue an operation when more than keep slots are free (a staged data
 * slot is not free); -1 otherwise (the op is not taken).  keep lets a
 * caller hold the last slots back for operations that must get in (a
 * run's close).
 */
int daq_ring_op_push(struct daq_ring *r, void *op, size_t keep);

/*
 * Consumer: wait up to timeout_s for the oldest item; 1 and *it filled (the
 * slot stays busy until daq_ring_release), 0 on timeout.
 */
int daq_ring_pop(struct daq_ring *r, struct daq_item *it, double timeout_s);
void daq_ring_release(struct daq_ring *r);

/* Bytes of sample storage, allocated once (daq_ring_new). */
size_t daq_ring_store_bytes(const struct daq_ring *r);

/* Slots in use and the total, for the fill figure. */
void daq_ring_fill(struct daq_ring *r, size_t *used, size_t *slots);

#endif
