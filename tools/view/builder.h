/* `nacre view`: renderers built on a worker thread (builder.c), so the frame loop keeps drawing
 * and answering while a material loads, a reload or an edit needs new resources, or the light
 * maps of a preview go in (issue 21: never unresponsive over half a second). The worker makes
 * the renderer (texture reads, pyramids, pipeline compiles), draws a frame at a small scale so a
 * driver that compiles at first use (lavapipe) does it there, and, for a `complete` request, runs
 * the staged light-map build to its end; the loop shows the previous picture meanwhile and swaps
 * when view_builder_take hands the renderer over. A request made while one is under way
 * replaces it (the newest wins): the one under way is dropped at its next frame. */
#ifndef NACRE_VIEW_BUILDER_H
#define NACRE_VIEW_BUILDER_H

#include <pthread.h>
#include <stdbool.h>

#include "nacre/nacre.h"
#include "nacre/scene.h"

typedef struct view_build_request {
    nacre_renderer_desc desc;  /* its material and scene as below; its mesh kept alive by the caller */
    nacre_material *material;  /* owned by the request (desc.material, or one object's), or NULL */
    /* Owned, or NULL: a shallow copy of a scene (desc.scene) whose objects array is its own
     * (one object's material replaced); what it points to is the caller's, kept alive. */
    nacre_scene *scene;
    nacre_material **materials; /* owned, with the array: the copy's own materials (a preview's) */
    uint32_t material_count;
    nacre_frame_desc frame;    /* the worker's frames (their lights: the light maps it builds) */
    bool complete;             /* run the staged light-map build to its end on the worker */
    int tag;                   /* the caller's: what the request was for */
} view_build_request;

typedef struct view_builder {
    nacre_context *ctx;
    pthread_t thread;
    bool started;
    pthread_mutex_t lock;
    pthread_cond_t wake;
    /* Under lock. */
    bool quit;
    bool has_next;             /* a request waits (next) */
    view_build_request next;
    bool working;              /* the worker has one (its own copy) */
    bool has_result;
    nacre_renderer *result;    /* NULL with result_err on failure */
    nacre_error result_err;
    int result_tag;
    double result_ms;          /* the request's time on the worker */
    unsigned result_frames;    /* the frames it drew there */
    unsigned delay_ms;         /* test hook ($NACRE_VIEW_BUILD_DELAY_MS): a slow build */
} view_builder;

/* Starts the worker; false (and err set) when the thread cannot be made. */
bool view_builder_start(view_builder *b, nacre_context *ctx, nacre_error *err);
/* Hands a request over (its material with it): it replaces one that has not been taken yet. */
void view_builder_request(view_builder *b, view_build_request *req);
/* A request waits or is under way, or a result waits to be taken. */
bool view_builder_busy(view_builder *b);
/* The finished request's renderer (NULL on failure, the message in *err): true when there was
 * one; *ms its time on the worker and *frames the frames drawn there (either may be NULL). */
bool view_builder_take(view_builder *b, nacre_renderer **out, nacre_error *err, int *tag, double *ms,
                       unsigned *frames);
/* Drops what waits and waits for the request under way to end (its renderer destroyed): before
 * the mesh or scene a request points to goes away. */
void view_builder_cancel_wait(view_builder *b);
/* Stops and joins the worker; a result not taken is destroyed. */
void view_builder_stop(view_builder *b);

#endif
