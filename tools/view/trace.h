/* `nacre view --trace`: each frame's work timed by phase (events and panel, renderer creation,
 * the light maps put in, the engine's frame, the copy and present) and, on exit, the frame
 * times' median and maximum with every frame over the half-second budget and what it did. */
#ifndef NACRE_VIEW_TRACE_H
#define NACRE_VIEW_TRACE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define VIEW_TRACE_BUDGET_MS 500.0

typedef enum view_phase {
    VIEW_PHASE_CREATE,  /* a new renderer (or a scene's): pipeline compiles, uploads */
    VIEW_PHASE_REFINE,  /* the light-map materials set on the preview */
    VIEW_PHASE_RENDER,  /* nacre_renderer_render: record, submit, wait */
    VIEW_PHASE_PRESENT, /* the copy into the swapchain with the panel, and present */
    VIEW_PHASE_COUNT
} view_phase;

typedef struct view_trace_frame {
    float ms;                       /* the whole frame */
    float phase_ms[VIEW_PHASE_COUNT];
    float gpu_ms;                   /* the engine frame's GPU timestamps */
    char passes[96];                /* the engine passes that ran */
    float scale;                    /* the engine frame's pixel_scale (0: no engine frame) */
    bool interacting;               /* the user (or --orbit) was dragging */
    uint32_t row_first, row_count;  /* the engine frame's band of rows (bands.h; count 0: all) */
} view_trace_frame;

typedef struct view_trace {
    bool on;
    view_trace_frame *frames, now; /* now: the frame being timed */
    size_t count, cap;
    double startup_ms;              /* before the first frame: window, context, swapchain, UI */
} view_trace;

void view_trace_add(view_trace *t, view_phase p, double ms);
/* The frame being timed is done: kept with its total `ms`; the next one starts empty. */
void view_trace_end_frame(view_trace *t, double ms);
/* Median and maximum of ms[0..n) (0 when n is 0); the count over `budget` in *over. */
void view_trace_stats(const float *ms, size_t n, double budget, double *median, double *max, size_t *over);
/* The summary lines (prefixed "view: trace: "). */
void view_trace_report(const view_trace *t, FILE *out);
void view_trace_free(view_trace *t);

#endif
