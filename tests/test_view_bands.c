/* The viewer's bands of rows (tools/view/bands.c, no GPU): a new renderer's picture starts with a
 * probe band, the rest sized from its cost per row to the target; a light renderer draws whole;
 * a view change, an edit or a new renderer starts the picture again; a drag or an animation
 * draws every row and ends the bands; the bands cover every row once, on workgroup rows. */
#include <stdio.h>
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

/* The cost of a band: `row_ms` a row, three times that in rows 128..383 when `mesh` (the
 * mesh's rows cost more than the background's). */
static double band_ms(uint32_t first, uint32_t count, double row_ms, bool mesh)
{
    double ms = 0;
    for (uint32_t y = first; y < first + count; ++y) ms += mesh && y >= 128 && y < 384 ? 3 * row_ms : row_ms;
    return ms;
}

/* Draws a picture of `h` rows until complete; the bands' rows in order, their costs in ms[]. */
static int picture(view_bands *b, const void *r, uint32_t h, double row_ms, bool mesh, uint32_t *first, uint32_t *count,
                   double *ms, int max)
{
    for (int n = 0; n < max; ++n) {
        nacre_frame_desc f = view(10);
        view_bands_plan(b, r, &f, h, n == 0, false);
        first[n] = f.row_first, count[n] = f.row_count;
        ms[n] = f.row_count ? band_ms(f.row_first, f.row_count, row_ms, mesh) : band_ms(0, h, row_ms, mesh);
        if (view_bands_drawn(b, &f, ms[n])) return n + 1;
    }
    return -1;
}

/* The bands cover rows 0..h once, in order, on workgroup rows. */
static void check_cover(const uint32_t *first, const uint32_t *count, int n, uint32_t h, const char *label)
{
    uint32_t next = 0;
    for (int i = 0; i < n; ++i) {
        CHECK_MSG(first[i] == next && count[i] > 0, "%s: band %d: %u+%u after row %u", label, i, first[i], count[i], next);
        CHECK_MSG(first[i] % NACRE_FRAME_ROW_ALIGN == 0 && (count[i] % NACRE_FRAME_ROW_ALIGN == 0 || first[i] + count[i] == h),
                  "%s: band %d on workgroup rows: %u+%u", label, i, first[i], count[i]);
        next = first[i] + count[i];
    }
    CHECK_MSG(next == h, "%s: the bands end at row %u of %u", label, next, h);
}

static void test_heavy(void)
{
    view_bands b = {0};
    static const int r1 = 1, r2 = 2, r3 = 3; /* three renderers: only their addresses count */
    uint32_t first[64], count[64];
    double ms[64];
    /* 480 rows at 1.4 ms a row (a 672 ms frame): a probe, then bands of 150 ms (104 rows). */
    int n = picture(&b, &r1, 480, 1.4, false, first, count, ms, 64);
    CHECK_MSG(n == 5, "bands of a heavy picture: %d", n);
    check_cover(first, count, n, 480, "uniform");
    for (int i = 0; i < n; ++i) CHECK_MSG(ms[i] <= VIEW_BAND_TARGET_MS, "band %d: %.0f ms", i, ms[i]);
    CHECK_MSG(count[0] == VIEW_BAND_PROBE_ROWS && count[1] == 104, "probe %u, then %u", count[0], count[1]);
    CHECK_MSG(b.bands == 5 && b.bands_ms > 671 && b.bands_ms < 673, "counted: %u bands, %.1f ms", b.bands, b.bands_ms);
    CHECK(!b.active);
    /* The same renderer again: its cost is known, no probe. */
    n = picture(&b, &r1, 480, 1.4, false, first, count, ms, 64);
    CHECK_MSG(n == 5 && count[0] == 104, "the next picture: %d bands, the first %u rows", n, count[0]);
    /* The mesh's rows three times the background's: the cheap probe does not size the rest
     * (each band at most twice the one before until one is heavy); no band near 0.5 s. */
    n = picture(&b, &r3, 480, 1.0, true, first, count, ms, 64);
    check_cover(first, count, n, 480, "mesh");
    double worst = 0;
    for (int i = 0; i < n; ++i) worst = ms[i] > worst ? ms[i] : worst;
    CHECK_MSG(n > 4 && worst <= 2 * VIEW_BAND_TARGET_MS, "the mesh's picture: %d bands, the heaviest %.0f ms", n, worst);
    printf("a picture of 480 rows, its middle 256 at 3 ms a row: %d bands, the heaviest %.0f ms\n", n, worst);
    /* A light renderer: bands growing from the probe; then whole frames. */
    n = picture(&b, &r2, 480, 0.3, false, first, count, ms, 64);
    check_cover(first, count, n, 480, "light");
    CHECK_MSG(n == 4 && count[0] == VIEW_BAND_PROBE_ROWS && count[1] == 128 && count[2] == 256,
              "a light renderer: %d frames (%u, %u, %u rows)", n, count[0], count[1], count[2]);
    n = picture(&b, &r2, 480, 0.3, false, first, count, ms, 64);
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
    CHECK_MSG(f.row_first == 64 && f.row_count == 72, "the next band, sized by the probe: %u+%u", f.row_first, f.row_count);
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
