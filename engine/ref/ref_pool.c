/* Worker threads for the reference: each stage is a list of independent items (pixel rows,
 * light-map rows) that the workers claim in order, while the calling thread waits and reports
 * progress. Items write disjoint outputs, so the image does not depend on the thread count. */
#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <time.h>

#include "ref_pool.h"

#define REPORT_INTERVAL_NS 100000000L /* 0.1 s */

typedef struct run_state {
    ref_pool *pool;
    ref_item_fn fn;
    void *ctx;
    const uint64_t *units;
    uint64_t unit;
    int n;
    atomic_int next;
    pthread_mutex_t lock;
    pthread_cond_t done;
    int running;
} run_state;

typedef struct worker {
    run_state *run;
    int index;
} worker;

static void work(run_state *r, int thread)
{
    for (;;) {
        if (atomic_load_explicit(&r->pool->cancel, memory_order_relaxed)) break;
        int i = atomic_fetch_add_explicit(&r->next, 1, memory_order_relaxed);
        if (i >= r->n) break;
        r->fn(r->ctx, i, thread);
        atomic_fetch_add_explicit(&r->pool->done_units, r->units ? r->units[i] : r->unit, memory_order_relaxed);
    }
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    run_state *r = w->run;
    work(r, w->index);
    pthread_mutex_lock(&r->lock);
    r->running--;
    pthread_cond_signal(&r->done);
    pthread_mutex_unlock(&r->lock);
    return NULL;
}

void ref_pool_report(ref_pool *p)
{
    if (!p->progress) return;
    double total = p->total_units ? (double)p->total_units : 1.0;
    double f = (double)atomic_load(&p->done_units) / total;
    if (f > 1) f = 1;
    if (!p->progress(p->progress_user, f)) atomic_store(&p->cancel, true);
}

bool ref_pool_run(ref_pool *p, int n, ref_item_fn fn, void *ctx, const uint64_t *units, uint64_t unit)
{
    if (atomic_load(&p->cancel)) return false;
    if (n <= 0) return true;
    run_state r = {.pool = p, .fn = fn, .ctx = ctx, .units = units, .unit = unit, .n = n};
    atomic_init(&r.next, 0);
    pthread_mutex_init(&r.lock, NULL);
    pthread_cond_init(&r.done, NULL);
    int want = p->threads < n ? p->threads : n;
    pthread_t *ids = malloc(sizeof *ids * (size_t)want);
    worker *ws = malloc(sizeof *ws * (size_t)want);
    int started = 0;
    if (ids && ws) {
        pthread_mutex_lock(&r.lock);
        for (int t = 0; t < want; ++t) {
            ws[t] = (worker){&r, t};
            r.running++;
            if (pthread_create(&ids[t], NULL, worker_main, &ws[t]) != 0) {
                r.running--;
                break;
            }
            started++;
        }
        while (r.running > 0) {
            struct timespec ts;
            clock_gettime(CLOCK_REALTIME, &ts);
            ts.tv_nsec += REPORT_INTERVAL_NS;
            if (ts.tv_nsec >= 1000000000L) ts.tv_sec++, ts.tv_nsec -= 1000000000L;
            int rc = pthread_cond_timedwait(&r.done, &r.lock, &ts);
            if (rc == ETIMEDOUT && r.running > 0) {
                /* The callback runs on the calling thread, outside the lock. */
                pthread_mutex_unlock(&r.lock);
                ref_pool_report(p);
                pthread_mutex_lock(&r.lock);
            }
        }
        pthread_mutex_unlock(&r.lock);
        for (int t = 0; t < started; ++t) pthread_join(ids[t], NULL);
    }
    /* No thread could start (or no memory for them): do the work here. */
    if (started == 0) work(&r, 0);
    /* Every stage reports at least once, so a callback can cancel between stages. */
    if (!atomic_load(&p->cancel)) ref_pool_report(p);
    free(ids);
    free(ws);
    pthread_mutex_destroy(&r.lock);
    pthread_cond_destroy(&r.done);
    return !atomic_load(&p->cancel);
}
