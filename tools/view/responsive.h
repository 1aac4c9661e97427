/* `nacre view`: what keeps the viewer answering (issue 21 point 3, docs/performance.md): the
 * pipeline cache's folder, and the render scale chosen from the last frames' times while the
 * user drags. Pure functions: tests/test_view_scale.c checks them without a window. */
#ifndef NACRE_VIEW_RESPONSIVE_H
#define NACRE_VIEW_RESPONSIVE_H

#include <stdbool.h>
#include <stddef.h>

/* The pipeline cache's folder into buf: `opt` (--pipeline-cache), else $XDG_CACHE_HOME/nacre,
 * else $HOME/.cache/nacre. NULL (no cache file) for "" or without either variable. */
const char *view_cache_dir(const char *opt, char *buf, size_t len);

/* The adaptive render scale (nacre_frame_desc.pixel_scale): while the user drags the camera,
 * the light or a slider, frames draw fewer pixels so that each fits `budget_ms`; idle, every
 * pixel. The cost of a frame is taken as proportional to its pixels (scale squared): the
 * estimate of a full frame is the largest ms / scale^2 of the last VIEW_SCALE_HISTORY frames
 * drawn (a slow frame lowers the scale at once; fast ones raise it as the slow one ages out). */
#define VIEW_SCALE_HISTORY 4
#define VIEW_SCALE_MIN 0.25f    /* a quarter of each axis at the least */
#define VIEW_SCALE_STEP 0.125f  /* scales are multiples of this: a change is at least one step */
#define VIEW_INTERACTIVE_MS 100.0f /* the budget of a frame while dragging (10 a second) */

typedef struct view_scale {
    float ms[VIEW_SCALE_HISTORY], scale[VIEW_SCALE_HISTORY]; /* the frames drawn, newest at i - 1 */
    int count, i;
    float current;                                          /* the last choice; 0: none yet (1) */
} view_scale;

/* A frame drawn at `scale` took `ms` (its engine frame's wall time). */
void view_scale_note(view_scale *s, float ms, float scale);
/* The scale of the next frame: 1 when not interacting or without history, else the largest
 * multiple of VIEW_SCALE_STEP in [VIEW_SCALE_MIN, 1] whose estimate fits budget_ms. Kept in
 * s->current. */
float view_scale_next(view_scale *s, bool interacting, float budget_ms);

#endif
