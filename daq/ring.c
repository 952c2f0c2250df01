/*
 * ring.c - the bounded single-producer single-consumer buffer (ring.h).
 *
 * A plain mutex and condition variable: the critical sections are a few
 * index updates, so the producer's worst case is waiting for the consumer
 * to move an index, never for storage.
 */
#include "daq/ring.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <time.h>

struct slot {
	enum daq_item_kind kind;
	uint32_t token;
	int64_t first_scan;
	uint32_t nscans;
	size_t dslot;		/* DATA: its place in store */
	void *op;
};

struct daq_ring {
	pthread_mutex_t mu;
	pthread_cond_t cv;
	struct slot *slots;
	/*
	 * Sample storage for the data slots only: nslots - reserve strides,
	 * used in the same FIFO order as the slots but indexed on their own
	 * (dhead, dcount), so the slots kept for operations cost no storage
	 * (64 of them were half a megabyte at 16 x 50 kHz).
	 */
	unsigned char *store;	/* ndata * stride bytes */
	size_t nslots, reserve, chunk, stride;	/* stride: bytes a data slot */
	size_t ndata, dhead, dcount;
	int elem;		/* bytes a count */
	size_t head;		/* oldest busy slot */
	size_t count;		/* busy slots, including one popped and not yet released */
	int staged;		/* a data slot handed out, not yet published: taken too */
	int popped;
};

int
daq_ring_new(size_t slots, size_t reserve, size_t chunk_scans, int nchan, int elem_bytes,
    struct daq_ring **out)
{
	struct daq_ring *r;

	*out = NULL;
	if (slots < reserve + 2 || chunk_scans == 0 || nchan <= 0 ||
	    (elem_bytes != 2 && elem_bytes != 4))
		return -1;
	if ((r = calloc(1, sizeof *r)) == NULL)
		return -1;
	r->nslots = slots;
	r->reserve = reserve;
	r->chunk = chunk_scans;
	r->elem = elem_bytes;
	r->stride = chunk_scans * (size_t)nchan * (size_t)elem_bytes;
	r->ndata = slots - reserve;
	r->slots = calloc(slots, sizeof *r->slots);
	r->store = calloc(r->ndata, r->stride);
	if (r->slots == NULL || r->store == NULL) {
		free(r->slots);
		free(r->store);
		free(r);
		return -1;
	}
	pthread_mutex_init(&r->mu, NULL);
	pthread_cond_init(&r->cv, NULL);
	*out = r;
	return 0;
}

void
daq_ring_free(struct daq_ring *r)
{
	if (r == NULL)
		return;
	pthread_mutex_destroy(&r->mu);
	pthread_cond_destroy(&r->cv);
	free(r->slots);
	free(r->store);
	free(r);
}

size_t
daq_ring_chunk_scans(const struct daq_ring *r)
{
	return r->chunk;
}

int
daq_ring_elem(const struct daq_ring *r)
{
	return r->elem;
}

void *
daq_ring_data_slot(struct daq_ring *r)
{
	size_t tail;
	unsigned char *p = NULL;

	pthread_mutex_lock(&r->mu);
	/* count + reserve < nslots also bounds dcount below ndata */
	if (!r->staged && r->count + r->reserve < r->nslots) {
		tail = (r->dhead + r->dcount) % r->ndata;
		p = r->store + tail * r->stride;
		r->staged = 1;
	}
	pthread_mutex_unlock(&r->mu);
	return p;
}

int
daq_ring_data_push(struct daq_ring *r, uint32_t token, int64_t first_scan, uint32_t nscans)
{
	struct slot *s;
	int rc = -1;

	pthread_mutex_lock(&r->mu);
	/* the staged slot was counted taken, so count < nslots here */
	if (r->staged && r->count < r->nslots) {
		s = &r->slots[(r->head + r->count) % r->nslots];
		s->kind = DAQ_ITEM_DATA;
		s->token = token;
		s->first_scan = first_scan;
		s->nscans = nscans;
		s->dslot = (r->dhead + r->dcount) % r->ndata;
		s->op = NULL;
		r->dcount++;
		r->count++;
		r->staged = 0;
		rc = 0;
		pthread_cond_signal(&r->cv);
	}
	pthread_mutex_unlock(&r->mu);
	return rc;
}

int
daq_ring_op_push(struct daq_ring *r, void *op, size_t keep)
{
	struct slot *s;
	int rc = -1;

	pthread_mutex_lock(&r->mu);
	if (r->count + (size_t)r->staged + keep < r->nslots) {
		s = &r->slots[(r->head + r->count) % r->nslots];
		s->kind = DAQ_ITEM_OP;
		s->op = op;
		s->nscans = 0;
		r->count++;
		rc = 0;
		pthread_cond_signal(&r->cv);
	}
	pthread_mutex_unlock(&r->mu);
	return rc;
}

int
daq_ring_pop(struct daq_ring *r, struct daq_item *it, double timeout_s)
{
	struct timespec ts;
	struct slot *s;
	double dl;
	int rc = 0;

	clock_gettime(CLOCK_REALTIME, &ts);
	dl = (double)ts.tv_sec + ts.tv_nsec * 1e-9 + timeout_s;
	ts.tv_sec = (time_t)floor(dl);
	ts.tv_nsec = (long)((dl - floor(dl)) * 1e9);
	pthread_mutex_lock(&r->mu);
	while (r->count == 0) {
		if (pthread_cond_timedwait(&r->cv, &r->mu, &ts) == ETIMEDOUT)
			break;
	}
	if (r->count > 0) {
		s = &r->slots[r->head];
		it->kind = s->kind;
		it->token = s->token;
		it->first_scan = s->first_scan;
		it->nscans = s->nscans;
		it->op = s->op;
		it->samples = s->kind == DAQ_ITEM_DATA ? r->store + s->dslot * r->stride : NULL;
		r->popped = 1;
		rc = 1;
	}
	pthread_mutex_unlock(&r->mu);
	return rc;
}

void
daq_ring_release(struct daq_ring *r)
{
	pthread_mutex_lock(&r->mu);
	if (r->popped) {
		if (r->slots[r->head].kind == DAQ_ITEM_DATA) {
			/* the oldest data slot is the oldest storage */
			r->dhead = (r->dhead + 1) % r->ndata;
			r->dcount--;
		}
		r->head = (r->head + 1) % r->nslots;
		r->count--;
		r->popped = 0;
	}
	pthread_mutex_unlock(&r->mu);
}

void
daq_ring_fill(struct daq_ring *r, size_t *used, size_t *slots)
{
	pthread_mutex_lock(&r->mu);
	*used = r->count;
	*slots = r->nslots;
	pthread_mutex_unlock(&r->mu);
}

size_t
daq_ring_store_bytes(const struct daq_ring *r)
{
	return r->ndata * r->stride;
}
