/* The light blur measured in the image, per channel: the 10-90% edge-spread width of a knife
 * edge's shadow, on the GPU and on the CPU reference (nacre/ref.h). test_render_knife holds the
 * blur law's second moments in the light maps; this test looks where a viewer does.
 *
 * An opaque black half-plane on the outer layer (an opacity map) shadows a white floor D below
 * under a light along the normal; the view is slanted, so through the open half the floor is
 * seen D tan(theta) across, shadowed part included, and each image row crosses the penumbra.
 * The profile of each channel is averaged over the middle rows and its 10% and 90% crossings
 * (linear between pixels) give the width in pixels. With the Gaussian propagation the edge is a
 * Gaussian's integral, whose 10-90% width is 2.563 sigma, sigma = R / 2, so:
 *  (a) per channel: `blur_per_depth` [0.6, 0.4, 0.2] gives radii 12, 8 and 4 mm; the light map's
 *      texel and the image's pixel add to every channel alike;
 *      widths squared add what the channels share, so red and blue fit width^2 = a R^2 + s and
 *      green is predicted;
 *  (b) the laws: one gap against the same depth in two, under "depth" the same widths, under
 *      "gap" those of R / sqrt 2;
 *  (c) a medium from its coefficients (sigma_s, nacre/optics.h): the widths (a)'s fit predicts
 *      for the derived radii, red widest;
 *  in every case the GPU's widths and the reference's agree. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/ref.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 128
#define LM 256
#define DEPTH_M 0.02f
#define REF_TOL 0.06   /* GPU against reference, relative (measured within 0.04) */
#define RATIO_TOL 0.1  /* a width against its prediction, relative (measured within 0.065; the laws differ by 0.29) */

static char g_map[512];

static void half_plane(double u, double v, const void *user, float rgba[4])
{
    (void)v, (void)user;
    rgba[0] = rgba[1] = rgba[2] = u < 0.5 ? 1.0f : 0.0f;
    rgba[3] = 1;
}

/* The knife over `gaps` clear gaps of DEPTH_M / gaps, then the white floor. */
static nacre_material *knife(int gaps, nacre_blur_law law, const float bpd[3])
{
    nacre_material *m = nacre_material_create_default(gaps + 1);
    m->propagation = NACRE_PROPAGATION_GAUSSIAN;
    m->taps = 64;
    m->lightmap_size = LM;
    m->specular_strength = 0;
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    m->blur_law = law;
    m->view_falloff_m = 1e3f; /* no view attenuation: the floor is seen whole */
    for (int c = 0; c < 3; ++c) m->blur_per_depth[c] = bpd[c];
    for (int k = 0; k <= gaps; ++k) {
        nacre_layer *l = &m->layers[k];
        l->depth_m = k > 0 ? DEPTH_M / gaps : 0.0f;
        l->opacity = k == gaps ? 1.0f : 0.0f;
        for (int c = 0; c < 3; ++c) l->base_color[c] = k == gaps ? 1.0f : 0.0f, l->blur[c] = k == 0 ? 0.0f : 1.0f;
    }
    m->layers[0].opacity_source = NACRE_SOURCE_MAP;
    m->layers[0].opacity_path = rt_strdup(g_map);
    m->layers[0].opacity = 1;
    return m;
}

/* 10-90% width of channel c's mean profile over the middle rows, in pixels (NAN: no edge). */
static double width(const nacre_image *img, int c)
{
    double prof[SIZE] = {0}, lo = INFINITY, hi = -INFINITY;
    int rows = 0;
    for (int y = SIZE / 2 - 8; y < SIZE / 2 + 8; ++y, ++rows)
        for (int x = 0; x < SIZE; ++x) prof[x] += img->rgba[4 * ((size_t)y * SIZE + x) + c];
    /* The floor's seen part: pixels covered and not behind the knife (which shows black, 0). */
    int x0 = -1, x1 = -1;
    for (int x = 0; x < SIZE; ++x) {
        prof[x] /= rows;
        bool seen = img->rgba[4 * ((size_t)(SIZE / 2) * SIZE + x) + 3] > 0.5f && prof[x] > 1e-4;
        if (seen && x0 < 0) x0 = x;
        if (seen) x1 = x;
    }
    if (x0 < 0 || x1 - x0 < 8) return NAN;
    for (int x = x0 + 1; x < x1; ++x) lo = fmin(lo, prof[x]), hi = fmax(hi, prof[x]);
    /* Crossings of lo + f (hi - lo), the profile rising or falling across the open half. */
    double at[2];
    const double f[2] = {0.1, 0.9};
    for (int i = 0; i < 2; ++i) {
        double t = lo + f[i] * (hi - lo);
        at[i] = NAN;
        for (int x = x0 + 1; x + 1 < x1; ++x)
            if ((prof[x] - t) * (prof[x + 1] - t) <= 0 && prof[x] != prof[x + 1]) {
                at[i] = x + (t - prof[x]) / (prof[x + 1] - prof[x]);
                break;
            }
    }
    return fabs(at[1] - at[0]);
}

typedef struct widths { double gpu[3], ref[3]; } widths;

static bool measure(nacre_context *ctx, const nacre_mesh *plane, const nacre_material *m, const char *what, widths *w)
{
    nacre_frame_desc f = {.camera = {.yaw_deg = 40, .pitch_deg = 0, .distance = 0.1f}, .light_count = 1};
    f.lights[0] = rt_dir_light(0, 0, 1, 1, 1, 1);
    nacre_image gpu = {0}, ref = {0};
    if (!rt_render(ctx, m, plane, SIZE, SIZE, NACRE_PATH_AUTO, &f, &gpu, NULL)) return false;
    nacre_error err = {0};
    nacre_ref_desc d = {.material = m, .mesh = plane, .width = SIZE, .height = SIZE, .frame = f, .tolerance = 5e-3,
                        .lightmap_size = LM};
    bool ok = nacre_ref_render(&d, &ref, &err) == NACRE_OK;
    CHECK_MSG(ok, "reference: %s", err.message);
    for (int c = 0; ok && c < 3; ++c) w->gpu[c] = width(&gpu, c), w->ref[c] = width(&ref, c);
    if (ok)
        printf("  %-34s 10-90%% widths px: gpu [%.2f %.2f %.2f], reference [%.2f %.2f %.2f]\n", what, w->gpu[0], w->gpu[1],
               w->gpu[2], w->ref[0], w->ref[1], w->ref[2]);
    for (int c = 0; ok && c < 3; ++c)
        CHECK_MSG(isfinite(w->gpu[c]) && fabs(w->gpu[c] / w->ref[c] - 1) < REF_TOL, "%s channel %d: gpu %.3f, reference %.3f",
                  what, c, w->gpu[c], w->ref[c]);
    nacre_image_free(&gpu);
    nacre_image_free(&ref);
    return ok;
}

/* Widths squared are g_a R^2 + g_s (R in mm, g_s what every channel shares: the light map's
 * texel, the pixel), fitted by (a) from red and blue, used by (c). */
static double g_a = NAN, g_s = NAN;

static double predicted(double R_mm) { return sqrt(g_a * R_mm * R_mm + g_s); }

static void test_channels_and_laws(nacre_context *ctx, const nacre_mesh *plane)
{
    const float bpd[3] = {0.6f, 0.4f, 0.2f}; /* radii 12, 8, 4 mm over the 20 mm */
    const double R[3] = {12, 8, 4};
    nacre_material *one = knife(1, NACRE_BLUR_LAW_GAP, bpd), *dep = knife(2, NACRE_BLUR_LAW_DEPTH, bpd),
                   *gap = knife(2, NACRE_BLUR_LAW_GAP, bpd);
    widths w1, wd, wg;
    if (measure(ctx, plane, one, "(a) one gap", &w1) && measure(ctx, plane, dep, "(b) two gaps, \"depth\"", &wd) &&
        measure(ctx, plane, gap, "(b) two gaps, \"gap\"", &wg)) {
        g_a = (w1.gpu[0] * w1.gpu[0] - w1.gpu[2] * w1.gpu[2]) / (R[0] * R[0] - R[2] * R[2]);
        g_s = w1.gpu[2] * w1.gpu[2] - g_a * R[2] * R[2];
        printf("  (a) width^2 = %.3f R^2 + %.3f (px, R in mm); green predicted %.2f px, measured %.2f; the Gaussian's "
               "2.563 sigma is %.2f px per mm of R\n",
               g_a, g_s, predicted(R[1]), w1.gpu[1], sqrt(g_a));
        CHECK_MSG(fabs(w1.gpu[1] / predicted(R[1]) - 1) < RATIO_TOL, "green %.3f px, predicted %.3f", w1.gpu[1],
                  predicted(R[1]));
        CHECK_MSG(g_a > 0 && w1.gpu[0] / w1.gpu[2] > 2, "red / blue %.3f: the channels are not blurred apart",
                  w1.gpu[0] / w1.gpu[2]);
        for (int c = 0; c < 3; ++c) {
            /* "gap" in two: R / sqrt 2 per channel. */
            const double want_gap = predicted(R[c] / sqrt(2.0));
            CHECK_MSG(fabs(wd.gpu[c] / w1.gpu[c] - 1) < RATIO_TOL, "depth law, channel %d: %.3f px against one gap's %.3f",
                      c, wd.gpu[c], w1.gpu[c]);
            CHECK_MSG(fabs(wg.gpu[c] / want_gap - 1) < RATIO_TOL, "gap law, channel %d: %.3f px, predicted %.3f", c,
                      wg.gpu[c], want_gap);
        }
    }
    nacre_material_destroy(one);
    nacre_material_destroy(dep);
    nacre_material_destroy(gap);
}

static void test_medium(nacre_context *ctx, const nacre_mesh *plane)
{
    if (!isfinite(g_a)) {
        CHECK_MSG(0, "(c) needs (a)'s fit: run test_channels_and_laws first");
        return;
    }
    const float bpd[3] = {1, 1, 1};
    nacre_material *m = knife(1, NACRE_BLUR_LAW_GAP, bpd);
    /* Per metre: sigma_s 5 per mm at g 0.9 (reduced 0.5), absorption rising to blue, so the
     * diffusion lengths are a few mm and differ by channel. */
    const float sa[3] = {5, 50, 200};
    for (int c = 0; c < 3; ++c) m->layers[1].sigma_a[c] = sa[c], m->layers[1].sigma_s[c] = 5e3f;
    m->layers[1].scatter_g = 0.9f;
    double r[3];
    nacre_material_light_radii(m, 1, r, NULL);
    widths w;
    if (measure(ctx, plane, m, "(c) a medium from its coefficients", &w)) {
        printf("  (c) derived radii [%.2f %.2f %.2f] mm: predicted widths [%.2f %.2f %.2f] px\n", r[0] * 1e3, r[1] * 1e3,
               r[2] * 1e3, predicted(r[0] * 1e3), predicted(r[1] * 1e3), predicted(r[2] * 1e3));
        CHECK(w.gpu[0] > w.gpu[1] && w.gpu[1] > w.gpu[2]);
        for (int c = 0; c < 3; ++c)
            CHECK_MSG(fabs(w.gpu[c] / predicted(r[c] * 1e3) - 1) < RATIO_TOL, "channel %d: %.3f px, predicted %.3f", c,
                      w.gpu[c], predicted(r[c] * 1e3));
    }
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_blur_law");
    (void)argc;
    rt_scratch(g_map, sizeof g_map, "blur_law_half_plane.png");
    CHECK(rt_write_texture(g_map, LM, LM, false, half_plane, NULL));
    nacre_context *ctx = rt_context_create();
    nacre_error err = {0};
    nacre_mesh *plane = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    if (plane) {
        NT_RUN_WITH(test_channels_and_laws, ctx, plane);
        NT_RUN_WITH(test_medium, ctx, plane);
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_blur_law");
}
