/* Light across chart seams (issue 21 point 2; docs/technique.md, "Chart seams"): on lm_seam.gltf
 * (tools/fixture/gen_fixture.c: a lit plate and a dark one whose UV0 islands lie 2 texels apart
 * at 512) under a material whose blur reaches about 14 texels, far past the gutter, for every
 * propagation (disc, gaussian, pyramid):
 *   - leak and darkening, measured in light map 1: each plate is lit evenly (flat, one
 *     directional light, ambient), so every texel of a plate must hold its interior's light;
 *     light taken from the other chart shows as the dark plate brightened and the lit one
 *     darkened beside the seam (about 20x and 0.5x without the chart-aware reads);
 *   - light-map mode against normal-taps in a view that shows both plates, within 40 dB (the
 *     check of test_lightmap_uv). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "render_util.h"
#include "testlib.h"
#include "shared.h"
#include "uv_seams.h"
#ifdef NACRE_TEST_REF
#include "nacre/ref.h"
#endif

#define SIZE 128
#define LM 512
#define SEAM_MAX 0.01   /* largest relative difference of a plate's texel from its interior */
#define PSNR_MIN 40.0

static const char *const PROP_NAME[NACRE_PROPAGATION_COUNT] = {"disc", "gaussian", "pyramid"};

static nacre_material *seam_material(nacre_lighting lighting, nacre_propagation prop)
{
    nacre_material *m = nacre_material_create_default(2);
    if (!m) return NULL;
    m->lighting = lighting;
    m->propagation = prop;
    m->lightmap_size = LM;
    const float base0[3] = {0.8f, 0.6f, 0.5f}, base1[3] = {0.7f, 0.15f, 0.1f};
    memcpy(m->layers[0].base_color, base0, sizeof base0);
    memcpy(m->layers[1].base_color, base1, sizeof base1);
    m->layers[0].opacity = 0.6f;
    m->layers[1].opacity = 1.0f;
    m->layers[1].depth_m = 0.003f; /* blur_per_depth 1: a 3 mm radius, 14 texels of 0.22 mm */
    return m;
}

/* Mean of light map texels x0..x1 of row y (channel c). */
static double row_mean(const nacre_image *lm, int y, int x0, int x1, int c)
{
    double s = 0;
    for (int x = x0; x <= x1; ++x) s += lm->rgba[4 * ((size_t)y * lm->width + (size_t)x) + (size_t)c];
    return s / (x1 - x0 + 1);
}

/* Largest relative difference of the covered texels of plate columns x0..x1 from the plate's
 * interior (columns i0..i1), over rows 0.1 .. 0.9 of the map. */
static double plate_deviation(const nacre_image *lm, int x0, int x1, int i0, int i1)
{
    double worst = 0;
    for (int y = LM / 10; y < LM - LM / 10; ++y)
        for (int c = 0; c < 3; ++c) {
            double ref = row_mean(lm, y, i0, i1, c);
            for (int x = x0; x <= x1; ++x) {
                const float *t = lm->rgba + 4 * ((size_t)y * lm->width + (size_t)x);
                if (!(t[3] > 0)) continue;
                double d = fabs(t[c] / ref - 1.0);
                if (!(d <= worst)) worst = d; /* NaN counts as the worst */
            }
        }
    return worst;
}

/* light-map | normal-taps | x10 difference, to $NACRE_BINARY_DIR/test-scratch/lightmap_seam_PROP.png */
static void write_sheet(const nacre_image *got, const nacre_image *want, const char *prop)
{
    nacre_image sheet = {3 * SIZE, SIZE, calloc((size_t)3 * SIZE * SIZE * 4, sizeof(float))};
    if (!sheet.rgba) return;
    for (int y = 0; y < SIZE; ++y)
        for (int x = 0; x < SIZE; ++x)
            for (int c = 0; c < 4; ++c) {
                size_t i = 4 * ((size_t)y * SIZE + x) + (size_t)c, row = (size_t)y * 3 * SIZE;
                float a = got->rgba[i], b = want->rgba[i];
                sheet.rgba[4 * (row + (size_t)x) + (size_t)c] = c == 3 ? 1 : a;
                sheet.rgba[4 * (row + SIZE + (size_t)x) + (size_t)c] = c == 3 ? 1 : b;
                sheet.rgba[4 * (row + 2 * SIZE + (size_t)x) + (size_t)c] = c == 3 ? 1 : 10 * fabsf(a - b);
            }
    char file[64], path[2048];
    snprintf(file, sizeof file, "lightmap_seam_%s.png", prop);
    nacre_image_write(rt_scratch(path, sizeof path, file), &sheet, NULL);
    free(sheet.rgba);
}

static void check_seam(nacre_context *ctx, const nacre_mesh *mesh, nacre_propagation prop)
{
    nacre_material *lm = seam_material(NACRE_LIGHTING_LIGHTMAP, prop);
    nacre_material *nt = seam_material(NACRE_LIGHTING_NORMAL_TAPS, prop);
    /* from behind the dark plate and above: both plates face the camera */
    nacre_frame_desc f = {.camera = {.yaw_deg = 215, .pitch_deg = 35}};
    nacre_image got = {0}, want = {0}, map = {0};
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    bool ok = lm && nt && rt_render(ctx, lm, mesh, SIZE, SIZE, NACRE_PATH_FRAGMENT, &f, &got, &r) &&
              rt_render(ctx, nt, mesh, SIZE, SIZE, NACRE_PATH_FRAGMENT, &f, &want, NULL);
    CHECK_MSG(ok, "render failed");
    if (ok) {
        nacre_result res = nacre_renderer_read_lightmap(r, 1, &map, &err);
        CHECK_MSG(res == NACRE_OK && map.width == LM, "light map 1: %s", err.message);
        if (res == NACRE_OK && map.width == LM) {
            /* plate A: u 0.05 .. 0.498 (texels 26 .. 254), B: u 0.502 .. 0.95 (257 .. 486) */
            double lit = plate_deviation(&map, 26, 254, 100, 180), dark = plate_deviation(&map, 257, 486, 333, 413);
            double beside = row_mean(&map, LM / 2, 257, 259, 0) / row_mean(&map, LM / 2, 333, 413, 0);
            printf("  %-8s lit plate off its interior by at most %.4f, dark plate by %.4f (its texels beside the seam "
                   "x%.3f its interior's red)\n",
                   PROP_NAME[prop], lit, dark, beside);
            CHECK_MSG(lit <= SEAM_MAX, "%s: the lit plate darkens by %.3f at the seam", PROP_NAME[prop], lit);
            CHECK_MSG(dark <= SEAM_MAX, "%s: light leaks onto the dark plate: %.3f", PROP_NAME[prop], dark);
        }
        write_sheet(&got, &want, PROP_NAME[prop]);
        size_t covered;
        double db = rt_psnr(&got, &want, &covered);
        CHECK_MSG(covered > 2000, "only %zu pixels cover both plates", covered);
        printf("  %-8s light-map mode against normal-taps: %.1f dB (need >= %.0f)\n", PROP_NAME[prop], db,
               PSNR_MIN);
        CHECK_MSG(db >= PSNR_MIN, "%s: %.1f dB < %.0f dB", PROP_NAME[prop], db, PSNR_MIN);
    }
    nacre_image_free(&got);
    nacre_image_free(&want);
    nacre_image_free(&map);
    nacre_renderer_destroy(r);
    nacre_material_destroy(lm);
    nacre_material_destroy(nt);
}

/* The chart map of lm_seam (engine/mesh/uv_seams.c): the plates are two charts, the 2-texel gap
 * split between them, the distances to the other chart exact along the middle row; and what the
 * map costs at 512 and 2048 (printed). */
static void check_chart_map(const nacre_mesh *mesh)
{
    uint32_t *map = malloc(sizeof *map * 2048 * 2048);
    CHECK(map != NULL);
    if (!map) return;
    nacre_error err = {0};
    uint32_t charts = 0;
    clock_t t0 = clock(); /* CPU time: the machine may be shared */
    nacre_result r = nacre_lm_chart_map(mesh, LM, NACRE_DILATE_GUTTER, map, &charts, &err);
    double t512 = (double)(clock() - t0) / CLOCKS_PER_SEC;
    CHECK_MSG(r == NACRE_OK, "%s", err.message);
    if (r == NACRE_OK) {
        const uint32_t *row = map + (size_t)(LM / 2) * LM;
        uint32_t a = NACRE_CHART_ID(row[140]), b = NACRE_CHART_ID(row[370]);
        CHECK_MSG(a != 0 && b != 0 && a != b && charts == 2, "plates' charts %u and %u of %u", a, b, charts);
        CHECK(NACRE_CHART_ID(row[254]) == a && NACRE_CHART_ID(row[255]) == a);
        CHECK(NACRE_CHART_ID(row[256]) == b && NACRE_CHART_ID(row[257]) == b);
        CHECK_MSG(NACRE_CHART_FREE(row[254]) == 2 && NACRE_CHART_FREE(row[255]) == 1 && NACRE_CHART_FREE(row[257]) == 2 &&
                      NACRE_CHART_FREE(row[140]) == 116,
                  "distances %u %u %u %u", NACRE_CHART_FREE(row[254]), NACRE_CHART_FREE(row[255]),
                  NACRE_CHART_FREE(row[257]), NACRE_CHART_FREE(row[140]));
        /* the gutter reaches 8 texels and no farther: A's ridge border is at texel 25.6 */
        CHECK(NACRE_CHART_ID(row[26 - 8]) == a && row[26 - 9] == 0);
    }
    t0 = clock();
    r = nacre_lm_chart_map(mesh, 2048, 4 * NACRE_DILATE_GUTTER, map, NULL, &err);
    printf("  chart map: %.1f ms CPU at 512, %.1f ms at 2048\n", 1e3 * t512,
           1e3 * (double)(clock() - t0) / CLOCKS_PER_SEC);
    CHECK(r == NACRE_OK);
    free(map);
}

#ifdef NACRE_TEST_REF
/* The CPU reference's light-map path (engine/ref/ref_lightmap.c) keeps charts apart too: its
 * light-map image against the GPU's normal-taps, pixel by pixel (the seam's leak is a few rows of
 * pixels 2-10x too bright or too dark, which a PSNR over the image dilutes). */
static void check_reference(nacre_context *ctx, const nacre_mesh *mesh)
{
    enum { RS = 64 };
    nacre_material *lm = seam_material(NACRE_LIGHTING_LIGHTMAP, NACRE_PROPAGATION_DISC);
    nacre_material *nt = seam_material(NACRE_LIGHTING_NORMAL_TAPS, NACRE_PROPAGATION_DISC);
    nacre_frame_desc f = {.camera = {.yaw_deg = 215, .pitch_deg = 35}};
    nacre_image ref = {0}, want = {0};
    nacre_error err = {0};
    nacre_result r = nacre_ref_render(&(nacre_ref_desc){.material = lm, .mesh = mesh, .width = RS, .height = RS,
                                                        .frame = f, .tolerance = 1e-3, .lightmap_size = LM},
                                      &ref, &err);
    CHECK_MSG(r == NACRE_OK, "reference: %s", err.message);
    bool ok = r == NACRE_OK && rt_render(ctx, nt, mesh, RS, RS, NACRE_PATH_FRAGMENT, &f, &want, NULL);
    if (ok) {
        /* pixels whose 3x3 neighbourhood both images cover: the silhouettes' coverage differs */
        double worst = 0, peak = 0;
        for (int y = 1; y < RS - 1; ++y)
            for (int x = 1; x < RS - 1; ++x) {
                bool inside = true;
                for (int d = 0; d < 9; ++d) {
                    size_t i = 4 * ((size_t)(y + d / 3 - 1) * RS + (size_t)(x + d % 3 - 1)) + 3;
                    inside = inside && ref.rgba[i] > 0.99f && want.rgba[i] > 0.99f;
                }
                const float *a = ref.rgba + 4 * ((size_t)y * RS + x), *b = want.rgba + 4 * ((size_t)y * RS + x);
                for (int c = 0; inside && c < 3; ++c) {
                    worst = fmax(worst, fabs((double)a[c] - b[c]));
                    peak = fmax(peak, b[c]);
                }
            }
        printf("  reference light-map mode against normal-taps: largest difference %.4f of the peak %.3f\n", worst,
               peak);
        CHECK_MSG(peak > 0 && worst <= 0.01 * peak, "the reference differs by %.4f (peak %.3f) at the seam", worst, peak);
    }
    nacre_image_free(&ref);
    nacre_image_free(&want);
    nacre_material_destroy(lm);
    nacre_material_destroy(nt);
}
#endif

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_lightmap_seam");
    (void)argc;
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_load(nt_src("tests/data/lm_seam.gltf"), &mesh, &err);
    CHECK_MSG(r == NACRE_OK, "lm_seam.gltf: %s", err.message);
    if (r != NACRE_OK) return nt_finish("test_lightmap_seam");
    /* UV0 itself: two islands, the layout the seams came from (and the reference's) */
    CHECK_MSG(mesh->lightmap_uv == NACRE_LIGHTMAP_UV_UV0, "lm_seam's light maps use %s",
              nacre_lightmap_uv_name(mesh->lightmap_uv));
    NT_CASE("chart map", check_chart_map(mesh));
    nacre_context *ctx = rt_context_create();
    NT_CASE("disc", check_seam(ctx, mesh, NACRE_PROPAGATION_DISC));
    NT_CASE("gaussian", check_seam(ctx, mesh, NACRE_PROPAGATION_GAUSSIAN));
    NT_CASE("pyramid", check_seam(ctx, mesh, NACRE_PROPAGATION_PYRAMID));
#ifdef NACRE_TEST_REF
    NT_CASE("reference", check_reference(ctx, mesh));
#endif
    rt_context_finish(ctx);
    nacre_mesh_destroy(mesh);
    return nt_finish("test_lightmap_seam");
}
