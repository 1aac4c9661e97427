/* The separable Gaussian propagation (material "propagation": "gaussian") against the Poisson
 * disc: its error against the converged reference of its own model, and what a light change
 * costs (docs/performance.md, "Separable propagation").
 *
 * The test: skin (the sample whose light blur is widest, a radius per channel) at 256-texel light
 * maps, the reads capped at 2, 6 and 32 a side (taps 4, 12, 64; the first two spread their reads
 * on its deeper layers), within CAP_TOL of the reference's exact Gaussian in the whole view, the
 * cap costing at most CAP_COST over the uncapped error; and the fetch model's reads within the
 * shader's bounds. Measured on lavapipe: RMSE 0.00242, 0.00216, 0.00216.
 *
 * --measure [DIR]: the table. For heart and deep32 (materials/), 256 and 512 light maps, the disc
 * and the Gaussian at every tap count: the propagation passes' GPU time per layer with the light
 * moving (the median of MOVING frames, each recomputing the light maps), the fetch floor per
 * layer (the bench's fetch model over the peak rate measured in the same run, nacre bench
 * --peak's best pattern, compute stage) and the error against `nacre ref` of the same
 * propagation (RMSE, linear, 64x64, the light-map reference at 512 texels, tolerance 1e-3).
 * References are cached in DIR (default prop-cost-out) as EXR.
 *
 * Usage: test_prop_cost [--measure [DIR [MATERIAL]]] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bench/bench.h"
#include "nacre/bench.h"
#include "nacre/ref.h"
#include "ref_store.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 64
#define REF_LIGHTMAP 512
#define REF_TOLERANCE 1e-3
#define MOVING 5
#define CAP_TOL 0.010  /* RMSE, linear: test_ref_gpu's light-map tolerance for the patch view */
#define CAP_COST 0.001 /* RMSE the cap may add to the uncapped (64 taps) */
#define PYR_COST 0.001 /* RMSE the pyramid may add to the exact Gaussian's (64 taps, uncapped here) */

static const int TAPS[] = {4, 8, 12, 16, 32, 64};
#define TAP_COUNT ((int)(sizeof TAPS / sizeof TAPS[0]))

static nacre_frame_desc frame_at(float light_dyaw)
{
    nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 15}, .light_count = 1};
    f.lights[0] = rt_dir_light(35 + light_dyaw, 40, 1, 1, 1, 1);
    return f;
}

/* The reference of m (its propagation, light-map size) in the default view, cached as EXR. */
static bool reference(const nacre_material *m, const nacre_mesh *mesh, const char *dir, nacre_image *out)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s-%s-%d.exr", dir ? dir : ".", m->name,
             m->propagation == NACRE_PROPAGATION_DISC ? "disc" : "gaussian", m->lightmap_size); /* the pyramid's model */
    nacre_error err = {0};
    if (dir && nacre_image_read(path, out, &err) == NACRE_OK) return true;
    double t0 = nt_now_s();
    nacre_ref_desc d = {.material = m,
                        .mesh = mesh,
                        .width = SIZE,
                        .height = SIZE,
                        .frame = frame_at(0),
                        .tolerance = REF_TOLERANCE,
                        .lightmap_size = REF_LIGHTMAP};
    nacre_result res = rt_ref_render(&d, out, NULL, &err);
    CHECK_MSG(res == NACRE_OK, "reference of %s: %s", m->name, err.message);
    if (res != NACRE_OK) return false;
    printf("reference %s: %.1f s\n", path, nt_now_s() - t0);
    fflush(stdout);
    if (dir) nacre_image_write(path, out, NULL);
    return true;
}

typedef struct point {
    double prop_ms;  /* propagation passes per layer, median over the moving frames */
    double rmse;     /* against the reference */
    double floor_ms; /* fetch floor per layer */
    double reads;    /* light-map-sized reads per texel per layer (the fetch model) */
} point;

/* The propagation passes of the frame just rendered (their run counts went up), ms. */
static double take_propagation(const nacre_stats *s, uint32_t *runs)
{
    double ms = 0;
    for (uint32_t i = 0; i < s->pass_count; ++i) {
        const nacre_pass_stats *p = &s->passes[i];
        if (p->runs == runs[i]) continue;
        runs[i] = p->runs;
        if (!strncmp(p->name, "propagate-", 10)) ms += p->last_ms;
    }
    return ms;
}

static bool measure(nacre_context *ctx, nacre_material *m, const nacre_mesh *mesh, const nacre_image *ref,
                    const double peak[2], point *out)
{
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_renderer_desc rd = {.material = m, .mesh = mesh, .width = SIZE, .height = SIZE};
    nacre_result res = nacre_renderer_create(ctx, &rd, &r, &err);
    CHECK_MSG(res == NACRE_OK, "renderer for %s: %s", m->name, err.message);
    if (res != NACRE_OK) return false;
    const nacre_stats *st = nacre_renderer_stats(r);
    uint32_t runs[NACRE_STATS_MAX_PASSES] = {0};
    nacre_frame_desc f = frame_at(0);
    nacre_image img = {0};
    res = nacre_renderer_render(r, &f, &err);
    if (res == NACRE_OK) res = nacre_renderer_read_image(r, &img, &err);
    CHECK_MSG(res == NACRE_OK, "render of %s: %s", m->name, err.message);
    take_propagation(st, runs);
    double ms[MOVING];
    int n = 0;
    for (int i = 0; i < MOVING && res == NACRE_OK && peak; ++i) {
        f = frame_at(7.0f * (float)(i + 1));
        if ((res = nacre_renderer_render(r, &f, &err)) == NACRE_OK) ms[n++] = take_propagation(st, runs);
    }
    const int steps = m->layer_count - 1;
    out->prop_ms = n ? bench_median(ms, n) / steps : NAN;
    bench_error e = {0};
    out->rmse = res == NACRE_OK && bench_compare(&img, ref, &e) ? e.rmse : NAN;
    bench_fetches pf = bench_propagate_fetches(m, !mesh->uv_density_uniform, mesh->uv_density_mean);
    double texels = (double)m->lightmap_size * m->lightmap_size;
    out->reads = pf.rgba16f / texels / steps;
    out->floor_ms = peak ? bench_fetch_ms(pf, 1.0, peak[0], peak[1]) / steps : NAN;
    nacre_image_free(&img);
    nacre_renderer_destroy(r);
    return res == NACRE_OK;
}

static nacre_material *load(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "materials/%s.json", name);
    nacre_material *m = NULL;
    nacre_error err = {0};
    nacre_result res = nacre_material_load(nt_src(path), &m, &err);
    CHECK_MSG(res == NACRE_OK, "%s: %s", path, err.message);
    return res == NACRE_OK ? m : NULL;
}

/* ---- the test ----------------------------------------------------------------------------- */

static void test_cap(nacre_context *ctx, const nacre_mesh *mesh)
{
    const char *name = "skin";
    nacre_material *m = load(name);
    if (!m) return;
    m->propagation = NACRE_PROPAGATION_GAUSSIAN;
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    m->lightmap_size = 256;
    nacre_image ref = {0};
    if (!reference(m, mesh, NULL, &ref)) {
        nacre_material_destroy(m);
        return;
    }
    static const int taps[] = {64, 12, 4}; /* uncapped first */
    double uncapped = NAN;
    for (int t = 0; t < 3; ++t) {
        m->taps = taps[t];
        point p;
        if (!measure(ctx, m, mesh, &ref, NULL, &p)) continue;
        if (t == 0) uncapped = p.rmse;
        CHECK_MSG(p.rmse <= uncapped + CAP_COST, "%d taps: the cap costs %.5f RMSE", taps[t], p.rmse - uncapped);
        printf("%s gaussian lm 256, %2d taps: rmse %.5f against the reference, %.1f reads a texel and layer\n", name,
               taps[t], p.rmse, p.reads);
        CHECK_MSG(p.rmse <= CAP_TOL, "%d taps: rmse %.5f > %.3f", taps[t], p.rmse, CAP_TOL);
        /* Each pass 1 + 2 min(pairs, taps/2) reads (pass v twice, skin's radii differing by
         * channel), pass v the centre's coverage besides, and a stretch texel a pass on a mesh of
         * varying density: at most 3 (taps + 1) + 1 + 2. */
        CHECK_MSG(p.reads >= 3 && p.reads <= 3.0 * (taps[t] + 1) + 3, "%d taps: %.2f reads", taps[t], p.reads);
    }
    /* The pyramid against the same model: its levels and their mixture stand for the exact
     * Gaussian; reads: level 0 and its shadowing, nine a texel of each level's quarter, the
     * coverage, the stretch texel, and per channel a trilinear read (at most a comb of 8). */
    m->propagation = NACRE_PROPAGATION_PYRAMID;
    point p;
    if (measure(ctx, m, mesh, &ref, NULL, &p)) {
        printf("%s pyramid lm 256: rmse %.5f against the reference (gaussian uncapped %.5f), %.1f reads a texel and "
               "layer\n",
               name, p.rmse, uncapped, p.reads);
        CHECK_MSG(p.rmse <= CAP_TOL && p.rmse <= uncapped + PYR_COST, "pyramid: rmse %.5f (gaussian %.5f)", p.rmse,
                  uncapped);
        CHECK_MSG(p.reads >= 4 && p.reads <= 1 + 3 + 1 + 1 + 3 * 2 * 8, "pyramid: %.2f reads", p.reads);
    }
    nacre_image_free(&ref);
    nacre_material_destroy(m);
}

/* ---- --measure ---------------------------------------------------------------------------- */

static void run_measure(nacre_context *ctx, const nacre_mesh *mesh, const char *dir, const char *only)
{
    mkdir(dir, 0777);
    nacre_peak_result pk;
    nacre_error err = {0};
    double peak[2] = {NAN, NAN};
    if (nacre_peak_measure(ctx, &(nacre_peak_desc){.size = 256, .repeats = 5}, &pk, &err) == NACRE_OK) {
        peak[0] = bench_peak_best(&pk, NACRE_PEAK_COMPUTE, NACRE_PEAK_RGBA8_SRGB);
        peak[1] = bench_peak_best(&pk, NACRE_PEAK_COMPUTE, NACRE_PEAK_RGBA16F);
    }
    printf("peak (compute, best pattern): rgba8 %.3f, rgba16f %.3f G fetches/s\n", peak[0] * 1e-9, peak[1] * 1e-9);
    printf(
        "| material | light map | taps | disc ms/layer | disc floor | disc x floor | disc RMSE | gaussian ms/layer | "
        "gaussian floor | gaussian x floor | gaussian RMSE | gaussian reads | gaussian / disc time |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    fflush(stdout);
    /* heart x4: its light radii 4x (blur_per_depth), the disc's reads the same, the Gaussian's
     * up to its cap, the pyramid's a level or two more of a quarter size each. */
    static const char *const mats[] = {"heart", "heart", "deep32", "skin"};
    static const float scales[] = {1, 4, 1, 1};
    static const int lms[] = {256, 512};
    char pyr_rows[8][320];
    int pyr_count = 0;
    for (int mi = 0; mi < 4; ++mi)
        for (int li = 0; li < 2; ++li) {
            if (only && strcmp(only, mats[mi])) continue;
            nacre_material *m = load(mats[mi]);
            if (!m) continue;
            char label[64];
            snprintf(label, sizeof label, scales[mi] != 1 ? "%s x%g" : "%s", mats[mi], scales[mi]);
            if (scales[mi] != 1) {
                for (int c = 0; c < 3; ++c) m->blur_per_depth[c] *= scales[mi];
                char name[64];
                snprintf(name, sizeof name, "%s-x%g", mats[mi], scales[mi]);
                free(m->name); /* the reference cache is named after it */
                m->name = rt_strdup(name);
            }
            m->lighting = NACRE_LIGHTING_LIGHTMAP;
            m->lightmap_size = lms[li];
            point disc12 = {NAN, NAN, NAN, NAN}, gauss64 = disc12;
            nacre_image ref[2] = {{0}, {0}};
            bool ok = true;
            for (int g = 0; g < 2; ++g) {
                m->propagation = (nacre_propagation)g;
                ok = ok && reference(m, mesh, dir, &ref[g]);
            }
            for (int t = 0; t < TAP_COUNT && ok; ++t) {
                point p[2];
                m->taps = TAPS[t];
                for (int g = 0; g < 2; ++g) {
                    m->propagation = (nacre_propagation)g;
                    measure(ctx, m, mesh, &ref[g], peak, &p[g]);
                }
                if (TAPS[t] == 12) disc12 = p[0];
                if (TAPS[t] == 64) gauss64 = p[1];
                printf("| %s | %d | %d | %.2f | %.2f | %.1f | %.5f | %.2f | %.2f | %.1f | %.5f | %.1f | %.2f |\n",
                       label, lms[li], TAPS[t], p[0].prop_ms, p[0].floor_ms, p[0].prop_ms / p[0].floor_ms, p[0].rmse,
                       p[1].prop_ms, p[1].floor_ms, p[1].prop_ms / p[1].floor_ms, p[1].rmse, p[1].reads,
                       p[1].prop_ms / p[0].prop_ms);
                fflush(stdout);
            }
            /* The pyramid reads no taps: one row, against the Gaussian's reference. */
            point py;
            m->propagation = NACRE_PROPAGATION_PYRAMID;
            if (ok && measure(ctx, m, mesh, &ref[1], peak, &py) && pyr_count < 8)
                snprintf(pyr_rows[pyr_count++], sizeof pyr_rows[0],
                         "| %s | %d | %.2f | %.2f | %.1f | %.5f | %.1f | %.5f | %.2f | %.2f |", label, lms[li], py.prop_ms,
                         py.floor_ms, py.prop_ms / py.floor_ms, py.rmse, py.reads, gauss64.rmse,
                         py.prop_ms / disc12.prop_ms, py.prop_ms / gauss64.prop_ms);
            for (int g = 0; g < 2; ++g) nacre_image_free(&ref[g]);
            nacre_material_destroy(m);
        }
    printf("\n| material | light map | pyramid ms/layer | pyramid floor | pyramid x floor | pyramid RMSE | pyramid reads | "
           "gaussian 64 RMSE | pyramid / disc 12 time | pyramid / gaussian 64 time |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < pyr_count; ++i) printf("%s\n", pyr_rows[i]);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_prop_cost");
    nacre_context *ctx = rt_context_create();
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("heart", &mesh, &err) == NACRE_OK);
    if (mesh && argc > 1 && !strcmp(argv[1], "--measure"))
        run_measure(ctx, mesh, argc > 2 ? argv[2] : "prop-cost-out", argc > 3 ? argv[3] : NULL);
    else if (mesh) NT_RUN_WITH(test_cap, ctx, mesh);
    nacre_mesh_destroy(mesh);
    rt_context_finish(ctx);
    return nt_finish("test_prop_cost");
}
