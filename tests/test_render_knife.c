/* Knife edge: the light blur of a stack must not depend on how its depth is sliced
 * (docs/technique.md section 4, "The blur law"; docs/physics.md section 3).
 *
 * An opaque half-plane on the outer layer (an opacity map, u < 1/2 opaque) casts a shadow edge
 * into the light maps under a light along the normal. The same total depth D is cut into
 * n = 1, 2, 4, 8 and 16 clear gaps above an opaque white layer, and the edge's width in the
 * deepest light map is measured as the standard deviation of its profile's derivative.
 *  (a) the radii: under "depth" the cumulative radius R at depth z is b z for every slicing and
 *      both laws agree on the first gap; under "gap" it is b D / sqrt(n) (CPU, exact).
 *  (b) the image: under "depth" the edge keeps its width within KNIFE_TOL for every n; every
 *      width is the predicted one within PREDICT_TOL: variances add, each step's disc giving
 *      r^2 sum(p_x^2) / 13 (the 12-tap set's second moment along u) and its bilinear reads
 *      about 1/6 texel^2;
 *  (c) the same consistency check fails for the talk's "gap" law: 16 slices make its edge under
 *      a third as wide (a quarter, but for the bilinear reads). A test that could not tell the
 *      laws apart would pass it.
 *  (d) propagation "gaussian": each step is a Gaussian of sigma = r/2 whose kernel has exactly
 *      that variance (bilinear reads included), so the width is sqrt(sum (r_k/2)^2): b D / 2
 *      under "depth" for every slicing, b D / (2 sqrt(n)) under "gap", within PREDICT_TOL, at 64
 *      taps (the reads one per two texels) and 12 (capped at 6 a side: spread out 4.3 texels).
 *  (e) propagation "pyramid": the same prediction within PREDICT_TOL. The level mixture's
 *      variance is exact in the mean over the texels (per texel an axis may be off by up to an
 *      eighth of its level's 4^l, the bilinear fraction), and the edge's profile, averaged along
 *      it, sees the mean: measured within 0.05% of the prediction for every slicing and law.
 * Measured on lavapipe: one gap 9.416 texels (predicted 9.417); "depth" 1.0007, 1.0027, 1.0063,
 * 1.0134 of that for 2 to 16 slices (the bilinear reads' share grows with the steps); "gap"
 * 0.709, 0.507, 0.373, 0.304, each within 0.3% of its prediction. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "poisson.h"
#include "render_util.h"
#include "testlib.h"

#define TEX 256           /* the opacity map and the light maps, texels per side */
#define PLANE_M 0.2       /* the built-in plane: metres per UV unit */
#define EDGE_TEXELS 16.0  /* one gap's light radius b D, in light-map texels */
#define DEPTH_M 1e-4      /* the stack's total depth: parallax and the base blur are nil at b x D */
#define KNIFE_TOL 0.03    /* relative change of the edge width allowed between slicings */
#define PREDICT_TOL 0.02  /* relative difference of a width from its prediction */

static const int SLICES[] = {1, 2, 4, 8, 16};
#define SLICE_COUNT ((int)(sizeof SLICES / sizeof SLICES[0]))

static double blur_per_depth(void) { return EDGE_TEXELS / TEX * PLANE_M / DEPTH_M; }

static void half_plane(double u, double v, const void *user, float rgba[4])
{
    (void)v, (void)user;
    rgba[0] = rgba[1] = rgba[2] = u < 0.5 ? 1.0f : 0.0f;
    rgba[3] = 1.0f;
}

/* gaps clear gaps of D / gaps under the outer half-plane, then an opaque white layer. */
static nacre_propagation g_prop = NACRE_PROPAGATION_DISC; /* (d) sets it */
static int g_taps = 12;

static nacre_material *sliced(int gaps, nacre_blur_law law, const char *opacity_map)
{
    nacre_material *m = nacre_material_create_default(gaps + 1);
    m->propagation = g_prop;
    m->taps = g_taps;
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    m->lightmap_size = TEX;
    m->specular_strength = 0;
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    m->blur_law = law;
    m->view_falloff_m = 1e3f;
    for (int c = 0; c < 3; ++c) m->blur_per_depth[c] = (float)blur_per_depth();
    for (int k = 0; k <= gaps; ++k) {
        nacre_layer *l = &m->layers[k];
        l->depth_m = k > 0 ? (float)(DEPTH_M / gaps) : 0.0f;
        l->opacity = k == gaps ? 1.0f : 0.0f;
        float b = k == gaps ? 1.0f : 0.0f;
        l->base_color[0] = l->base_color[1] = l->base_color[2] = b;
    }
    if (opacity_map) {
        m->layers[0].opacity_source = NACRE_SOURCE_MAP;
        m->layers[0].opacity_path = rt_strdup(opacity_map);
        m->layers[0].opacity = 1.0f;
    }
    return m;
}

/* ---- (a) the radii ------------------------------------------------------------------------ */

static void test_radii(void)
{
    const double b = blur_per_depth(), D = DEPTH_M;
    for (int s = 0; s < SLICE_COUNT; ++s) {
        int n = SLICES[s];
        nacre_material *dm = sliced(n, NACRE_BLUR_LAW_DEPTH, NULL), *gm = sliced(n, NACRE_BLUR_LAW_GAP, NULL);
        double worst = 0;
        for (int k = 1; k <= n; ++k) {
            double R[3], r[3], rg[3];
            nacre_material_light_radii(dm, k, r, R);
            nacre_material_light_radii(gm, k, rg, NULL);
            /* b is a float: compare with its float value. */
            double want = (double)dm->blur_per_depth[0] * k * (double)dm->layers[1].depth_m;
            worst = fmax(worst, fabs(R[0] / want - 1));
            if (k == 1) CHECK_MSG(r[0] == rg[0], "%d slices: the laws differ on the first gap (%g, %g)", n, r[0], rg[0]);
        }
        double Rg[3];
        nacre_material_light_radii(gm, n, NULL, Rg);
        printf("(a) %2d slices: depth law R(z_k) = b z_k to %.1e; gap law R(D) = %.4f b D\n", n, worst, Rg[0] / (b * D));
        CHECK_MSG(worst < 1e-6, "%d slices: depth law off by %.3g", n, worst);
        CHECK_MSG(fabs(Rg[0] / (b * D) * sqrt(n) - 1) < 1e-5, "%d slices: gap law R = %g b D", n, Rg[0] / (b * D));
        nacre_material_destroy(dm);
        nacre_material_destroy(gm);
    }
}

/* ---- (b), (c) the edge -------------------------------------------------------------------- */

/* The standard deviation, in texels, of the derivative of the light map's mean row profile: the
 * width of the shadow edge at u = 1/2. */
static double edge_width(const nacre_image *lm)
{
    double prof[TEX] = {0};
    for (int y = 0; y < lm->height; ++y)
        for (int x = 0; x < lm->width && x < TEX; ++x) prof[x] += lm->rgba[4 * ((size_t)y * lm->width + x)] / lm->height;
    double w = 0, s1 = 0, s2 = 0;
    /* Far enough from the map's borders that the coverage-normalized blur there plays no part. */
    for (int x = TEX / 4; x < 3 * TEX / 4 - 1; ++x) {
        double q = prof[x + 1] - prof[x], pos = x + 1.0; /* between texel centres x and x + 1 */
        w += q, s1 += q * pos, s2 += q * pos * pos;
    }
    double mean = s1 / w;
    return w > 0.5 ? sqrt(fmax(s2 / w - mean * mean, 0)) : NAN;
}

/* The predicted width of D in n gaps of radius r each (r = b D under "gap" law / sqrt(n)): a
 * 12-tap disc and the centre with equal weights has the variance r^2 sum(p_x^2) / 13 along u;
 * a bilinear read at a uniformly random fraction f adds E[f (1 - f)] = 1/6 texel^2; n steps add
 * n of each. */
static double predicted_width(int n, nacre_blur_law law)
{
#define NACRE_P(a, b) {a, b}
    static const double P12[12][2] = {NACRE_POISSON_12_LIST};
#undef NACRE_P
    double s = 0;
    for (int i = 0; i < 12; ++i) s += P12[i][0] * P12[i][0];
    double one = EDGE_TEXELS * EDGE_TEXELS * s / 13.0;
    return sqrt((law == NACRE_BLUR_LAW_GAP ? one / n : one) + n / 6.0);
}

/* The edge width in the deepest light map of each slicing; false on a render failure. */
static bool widths(nacre_context *ctx, const nacre_mesh *plane, const char *map, nacre_blur_law law, double *out)
{
    nacre_frame_desc f = {.camera = {.distance = 0.3f}, .light_count = 1};
    f.lights[0] = (nacre_light){.type = NACRE_LIGHT_DIRECTIONAL, .direction = {0, 0, 1}, .color = {1, 1, 1}, .intensity = 1};
    for (int s = 0; s < SLICE_COUNT; ++s) {
        nacre_material *m = sliced(SLICES[s], law, map);
        nacre_renderer *r = NULL;
        nacre_image img, lm;
        nacre_error err = {0};
        bool ok = rt_render(ctx, m, plane, 16, 16, NACRE_PATH_AUTO, &f, &img, &r);
        if (ok) {
            nacre_image_free(&img);
            ok = nacre_renderer_read_lightmap(r, SLICES[s], &lm, &err) == NACRE_OK;
            CHECK_MSG(ok, "light map %d: %s", SLICES[s], err.message);
            if (ok) out[s] = edge_width(&lm), nacre_image_free(&lm);
        }
        nacre_renderer_destroy(r);
        nacre_material_destroy(m);
        if (!ok) return false;
    }
    return true;
}

static double worst_change(const double *w)
{
    double worst = 0;
    for (int s = 1; s < SLICE_COUNT; ++s) worst = fmax(worst, fabs(w[s] / w[0] - 1));
    return worst;
}

static void test_edge(nacre_context *ctx, const nacre_mesh *plane, const char *map)
{
    double wd[SLICE_COUNT], wg[SLICE_COUNT];
    if (!widths(ctx, plane, map, NACRE_BLUR_LAW_DEPTH, wd) || !widths(ctx, plane, map, NACRE_BLUR_LAW_GAP, wg)) {
        CHECK(0);
        return;
    }
    for (int s = 0; s < SLICE_COUNT; ++s) {
        int n = SLICES[s];
        double pd = predicted_width(n, NACRE_BLUR_LAW_DEPTH), pg = predicted_width(n, NACRE_BLUR_LAW_GAP);
        printf("(b) %2d slices: edge width under \"depth\" %.3f texels (%.4f of one gap; predicted %.3f), under "
               "\"gap\" %.3f (%.4f; predicted %.3f)\n",
               n, wd[s], wd[s] / wd[0], pd, wg[s], wg[s] / wg[0], pg);
        CHECK_MSG(fabs(wd[s] / pd - 1) < PREDICT_TOL, "depth law, %d slices: width %.3f, predicted %.3f", n, wd[s], pd);
        CHECK_MSG(fabs(wg[s] / pg - 1) < PREDICT_TOL, "gap law, %d slices: width %.3f, predicted %.3f", n, wg[s], pg);
    }
    CHECK_MSG(wd[0] == wg[0], "one gap: the laws give %.4f and %.4f", wd[0], wg[0]);
    double d = worst_change(wd), g = worst_change(wg);
    printf("(b) depth law: widths within %.4f of one gap's; (c) gap law: %.4f (16 slices: %.3f)\n", d, g,
           wg[SLICE_COUNT - 1] / wg[0]);
    CHECK_MSG(d <= KNIFE_TOL, "depth law: the edge width changes by %.4f with the slicing, tol %g", d, KNIFE_TOL);
    /* The talk's law fails the same check. */
    CHECK_MSG(g > KNIFE_TOL, "gap law: the knife edge cannot see it (widths within %.4f)", g);
}

static void test_gaussian_edge(nacre_context *ctx, const nacre_mesh *plane, const char *map)
{
    static const int taps[] = {64, 12};
    g_prop = NACRE_PROPAGATION_GAUSSIAN;
    for (int t = 0; t < 2; ++t) {
        g_taps = taps[t];
        double wd[SLICE_COUNT], wg[SLICE_COUNT];
        if (!widths(ctx, plane, map, NACRE_BLUR_LAW_DEPTH, wd) || !widths(ctx, plane, map, NACRE_BLUR_LAW_GAP, wg)) {
            CHECK(0);
            break;
        }
        for (int s = 0; s < SLICE_COUNT; ++s) {
            int n = SLICES[s];
            double pd = 0.5 * EDGE_TEXELS, pg = pd / sqrt((double)n);
            printf("(d) gaussian, %2d taps, %2d slices: edge width under \"depth\" %.4f texels (predicted %.4f), "
                   "under \"gap\" %.4f (predicted %.4f)\n",
                   g_taps, n, wd[s], pd, wg[s], pg);
            CHECK_MSG(fabs(wd[s] / pd - 1) < PREDICT_TOL,
                      "gaussian, %d taps, depth law, %d slices: width %.4f, predicted %.4f", g_taps, n, wd[s], pd);
            CHECK_MSG(fabs(wg[s] / pg - 1) < PREDICT_TOL,
                      "gaussian, %d taps, gap law, %d slices: width %.4f, predicted %.4f", g_taps, n, wg[s], pg);
        }
    }
    g_prop = NACRE_PROPAGATION_DISC, g_taps = 12;
}

static void test_pyramid_edge(nacre_context *ctx, const nacre_mesh *plane, const char *map)
{
    g_prop = NACRE_PROPAGATION_PYRAMID;
    double wd[SLICE_COUNT], wg[SLICE_COUNT];
    if (!widths(ctx, plane, map, NACRE_BLUR_LAW_DEPTH, wd) || !widths(ctx, plane, map, NACRE_BLUR_LAW_GAP, wg)) {
        CHECK(0);
    } else {
        for (int s = 0; s < SLICE_COUNT; ++s) {
            int n = SLICES[s];
            double pd = 0.5 * EDGE_TEXELS, pg = pd / sqrt((double)n);
            printf("(e) pyramid, %2d slices: edge width under \"depth\" %.4f texels (predicted %.4f), under \"gap\" "
                   "%.4f (predicted %.4f)\n",
                   n, wd[s], pd, wg[s], pg);
            CHECK_MSG(fabs(wd[s] / pd - 1) < PREDICT_TOL, "pyramid, depth law, %d slices: width %.4f, predicted %.4f",
                      n, wd[s], pd);
            CHECK_MSG(fabs(wg[s] / pg - 1) < PREDICT_TOL, "pyramid, gap law, %d slices: width %.4f, predicted %.4f",
                      n, wg[s], pg);
        }
    }
    g_prop = NACRE_PROPAGATION_DISC;
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_knife");
    NT_RUN(test_radii);
    nacre_context *ctx = rt_context_create();
    nacre_mesh *plane = NULL;
    nacre_error err = {0};
    char map[1024];
    rt_scratch(map, sizeof map, "knife_half_plane.png");
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    CHECK(rt_write_texture(map, TEX, TEX, false, half_plane, NULL));
    if (plane) NT_RUN_WITH(test_edge, ctx, plane, map);
    if (plane) NT_RUN_WITH(test_gaussian_edge, ctx, plane, map);
    if (plane) NT_RUN_WITH(test_pyramid_edge, ctx, plane, map);
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_render_knife");
}
