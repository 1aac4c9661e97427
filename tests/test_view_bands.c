/* The viewer's bands of rows (tools/view/bands.c, no GPU): a new renderer's picture starts with a
 * probe band, the rest sized from its cost per row to the target; a light renderer draws whole;
 * a view change, an edit or a new renderer starts the picture again; a drag or an animation
 * draws every row and ends the bands; the bands cover every row once, on workgroup rows. */
#include <string.h>

#include "bands.h"
#include "testlib.h"

static nacre_frame_desc view(float yaw)
{
    nacre_frame_desc f;
    memset(&f, 0, sizeof f);
    f.camera.yaw_deg = yaw;
    return f;
}

/* Draws a picture of `h` rows at `row_ms` a row until complete; the bands' rows in order. */
static int picture(view_bands *b, const void *r, uint32_t h, double row_ms, uint32_t *first, uint32_t *count, int max)
{
    for (int n = 0; n < max; ++n) {
        nacre_frame_desc f = view(10);
        view_bands_plan(b, r, &f, h, n == 0, false);
        first[n] = f.row_first, count[n] = f.row_count;
        if (view_bands_drawn(b, &f, (f.row_count ? f.row_count : h) * row_ms)) return n + 1;
    }
    return -1;
}

static void test_heavy(void)
{
    view_bands b = {0};
    static const int r1 = 1, r2 = 2; /* two renderers: only their addresses count */
    uint32_t first[64], count[64];
    /* 480 rows at 1.4 ms a row (a 672 ms frame): a probe, then bands of 150 ms (104 rows). */
    int n = picture(&b, &r1, 480, 1.4, first, count, 64);
    CHECK_MSG(n == 5, "bands of a heavy picture: %d", n);
    uint32_t next = 0;
    for (int i = 0; i < n && i < 64; ++i) {
        CHECK_MSG(first[i] == next && count[i] > 0, "band %d: %u+%u after row %u", i, first[i], count[i], next);
        CHECK_MSG(first[i] % NACRE_FRAME_ROW_ALIGN == 0 && (count[i] % NACRE_FRAME_ROW_ALIGN == 0 || first[i] + count[i] == 480),
                  "band %d on workgroup rows: %u+%u", i, first[i], count[i]);
        CHECK_MSG(count[i] * 1.4 <= VIEW_BAND_TARGET_MS, "band %d: %u rows fit the target", i, count[i]);
        next = first[i] + count[i];
    }
    CHECK_MSG(count[0] == VIEW_BAND_PROBE_ROWS && count[1] == 104 && next == 480, "probe %u, then %u, to row %u",
              count[0], count[1], next);
    CHECK(!b.active);
    /* The same renderer again: its cost is known, no probe. */
    n = picture(&b, &r1, 480, 1.4, first, count, 64);
    CHECK_MSG(n == 5 && count[0] == 104, "the next picture: %d bands, the first %u rows", n, count[0]);
    /* A light renderer: a probe, then the rest in one; then whole frames. */
    n = picture(&b, &r2, 480, 0.3, first, count, 64);
    CHECK_MSG(n == 2 && count[0] == VIEW_BAND_PROBE_ROWS && first[1] == VIEW_BAND_PROBE_ROWS && count[1] == 480 - 64,
              "a light renderer: %d frames (%u+%u)", n, first[1], count[1]);
    n = picture(&b, &r2, 480, 0.3, first, count, 64);
    CHECK_MSG(n == 1 && count[0] == 0, "then whole frames: %d (%u rows)", n, count[0]);
}

static void test_restart(void)
{
    view_bands b = {0};
    static const int r = 1;
    nacre_frame_desc f = view(10);
    view_bands_plan(&b, &r, &f, 480, true, false);
    CHECK(!view_bands_drawn(&b, &f, 64 * 2.0)); /* 2 ms a row */
    f = view(10);
    view_bands_plan(&b, &r, &f, 480, false, false);
    CHECK_MSG(f.row_first == 64 && f.row_count == 72, "the next band: %u+%u", f.row_first, f.row_count);
    CHECK(!view_bands_drawn(&b, &f, 72 * 2.0));
    /* The view turned: from row 0. */
    f = view(20);
    view_bands_plan(&b, &r, &f, 480, false, false);
    CHECK_MSG(f.row_first == 0 && f.row_count == 72, "a new view starts again: %u+%u", f.row_first, f.row_count);
    CHECK(!view_bands_drawn(&b, &f, 72 * 2.0));
    /* An edit (same desc): from row 0 too. */
    f = view(20);
    view_bands_plan(&b, &r, &f, 480, true, false);
    CHECK_MSG(f.row_first == 0, "an edit starts again: %u", f.row_first);
    view_bands_drawn(&b, &f, 72 * 2.0);
    /* A drag (reduced scale) and an animation: every row, the bands ended. */
    f = view(30);
    f.pixel_scale = 0.5f;
    view_bands_plan(&b, &r, &f, 480, true, false);
    CHECK(f.row_count == 0 && !b.active && view_bands_drawn(&b, &f, 40));
    f = view(30);
    view_bands_plan(&b, &r, &f, 480, true, true);
    CHECK(f.row_count == 0 && !b.active && view_bands_drawn(&b, &f, 900));
    /* A new renderer forgets the cost: a probe again. */
    static const int r2 = 2;
    f = view(30);
    view_bands_plan(&b, &r2, &f, 480, true, false);
    CHECK_MSG(f.row_first == 0 && f.row_count == VIEW_BAND_PROBE_ROWS, "a new renderer probes: %u", f.row_count);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_view_bands");
    NT_RUN(test_heavy);
    NT_RUN(test_restart);
    return nt_finish("test_view_bands");
}
