/* `nacre view`: a heavy full-resolution frame drawn in bands of rows over several loop
 * iterations (nacre_frame_desc row_first, row_count; issue 21 point 3, docs/performance.md),
 * so that no iteration holds the loop (or lavapipe's single queue) for long; the window keeps
 * the last complete picture meanwhile. Pure: tests/test_view_bands.c checks it without a GPU. */
#ifndef NACRE_VIEW_BANDS_H
#define NACRE_VIEW_BANDS_H

#include <stdbool.h>
#include <stdint.h>

#include "nacre/nacre.h"

#define VIEW_BAND_BUDGET_MS 250.0  /* a full-resolution frame over this is drawn in bands */
#define VIEW_BAND_TARGET_MS 150.0  /* what each band aims at */
#define VIEW_BAND_PROBE_ROWS 64u   /* a new renderer's first band: its cost per row unknown; the next
                                      at most twice the one before until a picture is complete */

typedef struct view_bands {
    const void *renderer;       /* whose cost per row is known */
    /* A full-resolution row's cost: of the last complete picture (a whole frame's mean, or its
     * bands' heaviest: the mesh's rows cost more than the background's); 0: unknown. */
    double row_ms;
    double picture_ms;          /* the heaviest row cost of the bands since (a restart keeps it) */
    uint32_t last_rows;         /* the last band's rows: without row_ms, each band at most twice it */
    bool active;                /* a picture under way in bands: the window shows the last complete one */
    uint32_t next, height;      /* the next band's first row, of the rows the bands draw */
    uint32_t drawn_h;           /* the rows of the frame planned last */
    uint32_t bands;             /* of the picture under way (or the last complete one) */
    double bands_ms;            /* their frames' ms together */
    nacre_frame_desc view;      /* the frame the bands draw (rows zero) */
} view_bands;

/* Before a frame of `renderer`, `height` rows drawn: fd's band. `changed`: something other than
 * the frame desc changed the picture (an edit, a pose), so a picture under way starts again, as
 * it does when the desc differs. A reduced pixel_scale (a drag) or `whole` (an animation playing:
 * every frame a new picture) draws every row and ends the bands. */
void view_bands_plan(view_bands *b, const void *renderer, nacre_frame_desc *fd, uint32_t height, bool changed,
                     bool whole);
/* After it, drawn in `ms`: true when the picture is complete (a whole frame or the last band). */
bool view_bands_drawn(view_bands *b, const nacre_frame_desc *fd, double ms);

#endif
