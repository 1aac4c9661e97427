/* Internal to the reference (engine/ref): worker threads and progress (ref_pool.c). */
#ifndef NACRE_REF_POOL_H
#define NACRE_REF_POOL_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "nacre/ref.h"

typedef struct ref_pool {
    int threads;
    nacre_ref_progress_fn progress;
    void *progress_user;
    uint64_t total_units;
    atomic_uint_fast64_t done_units;
    atomic_bool cancel;
} ref_pool;

typedef void (*ref_item_fn)(void *ctx, int item, int thread);
/* Runs fn(ctx, i, thread) for i in [0, n) on the pool's threads (items claimed in order, each
 * writing only its own outputs, so the result does not depend on the thread count). Item i
 * adds units[i] (or `unit` when units is NULL) to the progress count, which the calling thread
 * reports. Returns false when the progress callback cancelled. */
bool ref_pool_run(ref_pool *p, int n, ref_item_fn fn, void *ctx, const uint64_t *units, uint64_t unit);
void ref_pool_report(ref_pool *p);

#endif
