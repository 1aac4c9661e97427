/* The viewer's worker thread (builder.h). The context serializes its queue, pools and pipeline
 * list (nacre.h, "Threads"); a renderer is used by one thread at a time: the worker's until
 * view_builder_take hands it to the loop under the lock. */
#include "builder.h"

#include "nacre/util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The worker's frames: a small part of the picture, enough for first-use compiles. */
#define BUILD_FRAME_SCALE 0.125f

static void free_request(view_build_request *r)
{
    nacre_material_destroy(r->material);
    if (r->scene) free(r->scene->objects);
    free(r->scene);
    for (uint32_t i = 0; i < r->material_count; ++i) nacre_material_destroy(r->materials[i]);
    free(r->materials);
    memset(r, 0, sizeof *r);
}

/* A newer request, or the end: the one under way is dropped. */
static bool superseded(view_builder *b)
{
    pthread_mutex_lock(&b->lock);
    bool s = b->has_next || b->quit;
    pthread_mutex_unlock(&b->lock);
    return s;
}

static void sleep_ms(unsigned ms)
{
    struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static nacre_result build(view_builder *b, view_build_request *req, nacre_renderer **out, unsigned *frames,
                          nacre_error *err)
{
    if (b->delay_ms) sleep_ms(b->delay_ms);
    nacre_renderer *r = NULL;
    nacre_result res = nacre_renderer_create(b->ctx, &req->desc, &r, err);
    nacre_frame_desc f = req->frame;
    f.pixel_scale = BUILD_FRAME_SCALE;
    f.env_specular = NULL; /* the loop's, which it may replace meanwhile; it is read by the composite alone */
    /* One frame compiles what the driver compiles at first use; complete: the light maps too. */
    bool more = true;
    while (res == NACRE_OK && more && !superseded(b)) {
        res = nacre_renderer_render(r, &f, err);
        ++*frames;
        more = req->complete && nacre_renderer_refining(r, NULL, NULL);
    }
    if (res != NACRE_OK || more) { /* failed, or dropped for a newer request */
        nacre_renderer_destroy(r);
        r = NULL;
    }
    *out = r;
    return res;
}

static void *worker(void *user)
{
    view_builder *b = user;
    pthread_mutex_lock(&b->lock);
    for (;;) {
        while (!b->quit && !b->has_next) pthread_cond_wait(&b->wake, &b->lock);
        if (b->quit) break;
        view_build_request req = b->next;
        b->has_next = false;
        b->working = true;
        pthread_mutex_unlock(&b->lock);

        double t0 = nacre_now_ms();
        nacre_error err = {0};
        nacre_renderer *r = NULL;
        unsigned frames = 0;
        nacre_result res = build(b, &req, &r, &frames, &err);
        double ms = nacre_now_ms() - t0;
        int tag = req.tag;
        free_request(&req);

        pthread_mutex_lock(&b->lock);
        b->working = false;
        pthread_cond_broadcast(&b->wake); /* view_builder_cancel_wait */
        if (res == NACRE_OK && !r) continue; /* dropped: the newer one is next */
        if (b->has_result) nacre_renderer_destroy(b->result); /* never taken: replaced */
        b->has_result = true, b->result = r, b->result_err = err, b->result_tag = tag, b->result_ms = ms;
        b->result_frames = frames;
    }
    pthread_mutex_unlock(&b->lock);
    return NULL;
}

bool view_builder_start(view_builder *b, nacre_context *ctx, nacre_error *err)
{
    memset(b, 0, sizeof *b);
    b->ctx = ctx;
    const char *delay = getenv("NACRE_VIEW_BUILD_DELAY_MS");
    if (delay) b->delay_ms = (unsigned)strtoul(delay, NULL, 10);
    pthread_mutex_init(&b->lock, NULL);
    pthread_cond_init(&b->wake, NULL);
    if (pthread_create(&b->thread, NULL, worker, b) != 0) {
        snprintf(err->message, sizeof err->message, "cannot start the viewer's build thread");
        err->code = NACRE_ERROR_OUT_OF_MEMORY;
        pthread_mutex_destroy(&b->lock);
        pthread_cond_destroy(&b->wake);
        return false;
    }
    b->started = true;
    return true;
}

void view_builder_request(view_builder *b, view_build_request *req)
{
    pthread_mutex_lock(&b->lock);
    if (b->has_next) free_request(&b->next);
    b->next = *req;
    b->has_next = true;
    memset(req, 0, sizeof *req);
    pthread_cond_broadcast(&b->wake);
    pthread_mutex_unlock(&b->lock);
}

bool view_builder_busy(view_builder *b)
{
    if (!b->started) return false;
    pthread_mutex_lock(&b->lock);
    bool busy = b->has_next || b->working || b->has_result;
    pthread_mutex_unlock(&b->lock);
    return busy;
}

bool view_builder_take(view_builder *b, nacre_renderer **out, nacre_error *err, int *tag, double *ms,
                       unsigned *frames)
{
    if (!b->started) return false;
    pthread_mutex_lock(&b->lock);
    bool have = b->has_result && !b->has_next; /* a newer request makes this one stale */
    if (have) {
        *out = b->result, *err = b->result_err, *tag = b->result_tag;
        if (ms) *ms = b->result_ms;
        if (frames) *frames = b->result_frames;
        b->has_result = false, b->result = NULL;
    }
    pthread_mutex_unlock(&b->lock);
    return have;
}

void view_builder_cancel_wait(view_builder *b)
{
    if (!b->started) return;
    pthread_mutex_lock(&b->lock);
    if (b->has_next) free_request(&b->next), b->has_next = false;
    while (b->working) pthread_cond_wait(&b->wake, &b->lock);
    if (b->has_result) nacre_renderer_destroy(b->result), b->has_result = false, b->result = NULL;
    pthread_mutex_unlock(&b->lock);
}

void view_builder_stop(view_builder *b)
{
    if (!b->started) return;
    pthread_mutex_lock(&b->lock);
    b->quit = true;
    if (b->has_next) free_request(&b->next), b->has_next = false;
    pthread_cond_broadcast(&b->wake);
    pthread_mutex_unlock(&b->lock);
    pthread_join(b->thread, NULL);
    if (b->has_result) nacre_renderer_destroy(b->result);
    pthread_mutex_destroy(&b->lock);
    pthread_cond_destroy(&b->wake);
    memset(b, 0, sizeof *b);
}
