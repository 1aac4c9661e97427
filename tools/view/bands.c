/* The viewer's bands of rows (bands.h). */
#include "bands.h"

#include <string.h>

static bool reduced(const nacre_frame_desc *fd) { return fd->pixel_scale > 0 && fd->pixel_scale < 1; }

void view_bands_plan(view_bands *b, const void *renderer, nacre_frame_desc *fd, uint32_t height, bool changed,
                     bool whole)
{
    fd->row_first = fd->row_count = 0;
    b->drawn_h = height;
    if (renderer != b->renderer)
        b->renderer = renderer, b->row_ms = b->picture_ms = 0, b->last_rows = 0, b->active = false;
    if (reduced(fd) || whole || height <= NACRE_FRAME_ROW_ALIGN) {
        b->active = false;
        return;
    }
    if (b->active && (changed || b->height != height || memcmp(fd, &b->view, sizeof *fd) != 0)) b->active = false;
    if (!b->active) {
        if (b->row_ms > 0 && b->row_ms * height <= VIEW_BAND_BUDGET_MS) return; /* light enough: whole */
        b->active = true, b->next = 0, b->height = height, b->view = *fd; /* what was learned stays */
        b->bands = 0, b->bands_ms = 0;
    }
    double rate = b->row_ms > b->picture_ms ? b->row_ms : b->picture_ms;
    double fit = rate > 0 ? VIEW_BAND_TARGET_MS / rate : VIEW_BAND_PROBE_ROWS;
    if (!b->row_ms && b->last_rows && fit > 2.0 * b->last_rows) fit = 2.0 * b->last_rows; /* a slow start */
    uint32_t rows = fit >= height ? height : (uint32_t)fit / NACRE_FRAME_ROW_ALIGN * NACRE_FRAME_ROW_ALIGN;
    if (rows < NACRE_FRAME_ROW_ALIGN) rows = NACRE_FRAME_ROW_ALIGN;
    if (rows >= height - b->next) rows = height - b->next;
    if (b->next == 0 && rows == height) { /* the whole picture in one: a plain frame */
        b->active = false;
        return;
    }
    fd->row_first = b->next, fd->row_count = rows;
}

bool view_bands_drawn(view_bands *b, const nacre_frame_desc *fd, double ms)
{
    if (reduced(fd)) return true; /* a drag's frames: their cost is the adaptive scale's */
    if (!fd->row_count) { /* a whole frame */
        if (b->drawn_h && ms > 0) b->row_ms = ms / b->drawn_h;
        return true;
    }
    double rate = ms / fd->row_count;
    if (rate > b->picture_ms) b->picture_ms = rate;
    b->last_rows = fd->row_count;
    b->bands++, b->bands_ms += ms;
    b->next = fd->row_first + fd->row_count;
    if (b->next < b->height) return false;
    b->active = false, b->row_ms = b->picture_ms, b->picture_ms = 0;
    return true;
}
