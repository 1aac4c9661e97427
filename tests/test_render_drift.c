/* No drift: every blur keeps a spot of light where it is (shaders/poisson.h, docs/technique.md
 * section 2). Off-centre tap sets moved the light by a tenth of the radius per propagation step,
 * always the same way.
 *  (a) CPU: every tap set sums to zero, no tap lies outside the unit disc, the outermost lies on
 *      it, and the 12-tap set is the talk's vTaps shifted by minus their mean and rescaled.
 *  (b) light-map mode: a spot of light in the outer light map (a dome in the outer normal map
 *      under a light along the plane's normal) propagated through 32 steps of 2 texels (33
 *      layers) keeps its centroid in every light map, at every tap count.
 *  (c) normal-taps and blurred-normal: the light reaching a layer at the cumulative radius of
 *      those 32 steps (2 sqrt(32) texels), seen head-on, keeps its centroid in the image. These
 *      modes blur once per layer, at the layer's cumulative radius, so a two-layer stack with
 *      that radius reads exactly what the 33rd layer of the deep stack would.
 *  (d) the base blur: a spot in the inner layer's base map blurred over the same radius.
 *  (e) (b) with propagation "gaussian": the centroid as in (b), and the spread: each step adds
 *      exactly sigma^2 = (r/2)^2 = 1 texel^2 to the light map's variance per axis (the kernel's
 *      centre weight makes it so), so layer k's variance is layer 0's + k, within VAR_TOL.
 *  (f) (e) with propagation "pyramid" (no taps: one run), at steps of 2 texels (levels 0 and 1
 *      mixed) and 6 (levels 1 to 3): the level mixture's variance is solved for per texel, exact
 *      in the mean over the texels, so the spread holds within VAR_TOL (measured 0.0003 and
 *      0.0010), the centroid within DRIFT_TOL (0.0003, 0.0006).
 *  (g) (f) at 6 texels on the plane stretched 2x along u: the comb (below), ANISO_VAR_TOL.
 * The centroid may move by at most DRIFT_TOL texels (of the light map, normal map or base map),
 * a twentieth of a texel. Measured on lavapipe: at most 0.001 in (b), 0.012 with normal taps,
 * 0.002 in (d); blurred-normal reads no taps, and its 0.036 (the same at every tap count) comes
 * from the normal map's 8-bit mip chain. The tap sets before centring moved it by 0.9 to 6.4
 * texels in (b) (12 taps: 0.101 of the radius per step) and 0.15 to 1.14 in (c) and (d). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "poisson.h"
#include "render_util.h"
#include "testlib.h"

static const double PI = 3.14159265358979323846;

#define DRIFT_TOL 0.05     /* texels */
#define VAR_TOL 0.01       /* of the predicted variance, (e) */
#define ANISO_VAR_TOL 0.02 /* (g): the comb's reads carry the centre's bilinear variance */
#define TEX 256            /* light maps, normal map and base map: texels per side */
#define STEP_TEXELS 2.0    /* light radius per propagation step */
#define STEPS 32
#define SPOT_TEXELS 6.0    /* the spot's radius */
#define PLANE_M 0.2        /* the built-in plane: metres per UV unit */
#define BLUR_PER_DEPTH 1000.0f /* the file format's largest: depths stay tiny, parallax negligible */
#define IMG 256
#define CAM_DIST_M 0.3f
#define CAM_FOV_DEG 10.0f

static const int TAPS[] = {1, 4, 8, 12, 16, 32, 64};
#define TAP_SETS ((int)(sizeof TAPS / sizeof TAPS[0]))

#define NACRE_P(a, b) {a, b}
static const double P4[4][2] = {NACRE_POISSON_4_LIST}, P8[8][2] = {NACRE_POISSON_8_LIST},
                    P12[12][2] = {NACRE_POISSON_12_LIST}, P16[16][2] = {NACRE_POISSON_16_LIST},
                    P32[32][2] = {NACRE_POISSON_32_LIST}, P64[64][2] = {NACRE_POISSON_64_LIST},
                    TALK12[12][2] = {NACRE_POISSON_12_TALK_LIST};
#undef NACRE_P

static void test_tap_sets(void)
{
    const double (*sets[])[2] = {P4, P8, P12, P16, P32, P64};
    const int counts[] = {4, 8, 12, 16, 32, 64};
    for (int s = 0; s < 6; ++s) {
        double sx = 0, sy = 0, rmax = 0;
        for (int i = 0; i < counts[s]; ++i) {
            sx += sets[s][i][0], sy += sets[s][i][1];
            rmax = fmax(rmax, hypot(sets[s][i][0], sets[s][i][1]));
        }
        /* Printed to 6 decimals: each coordinate is within 5e-7 of the centred value. */
        double mean = hypot(sx, sy) / (counts[s] + 1);
        printf("(a) %2d taps: mean offset with the centre %.2e of the radius, outermost tap at %.6f\n", counts[s], mean,
               rmax);
        CHECK_MSG(mean < 1e-6, "%d taps: mean offset %.3g of the radius", counts[s], mean);
        CHECK_MSG(rmax <= 1.0 + 1e-6 && rmax >= 1.0 - 1e-6, "%d taps: outermost tap at %.7f", counts[s], rmax);
    }
    /* The talk's pattern, recognisable: p = (talk - mean(talk)) / scale for one scale. */
    double mx = 0, my = 0, worst = 0, scale = 0;
    for (int i = 0; i < 12; ++i) mx += TALK12[i][0] / 12, my += TALK12[i][1] / 12;
    for (int i = 0; i < 12; ++i) scale = fmax(scale, hypot(TALK12[i][0] - mx, TALK12[i][1] - my));
    for (int i = 0; i < 12; ++i)
        for (int c = 0; c < 2; ++c)
            worst = fmax(worst, fabs(P12[i][c] - (TALK12[i][c] - (c ? my : mx)) / scale));
    printf("(a) 12 taps = (talk's vTaps - (%.6f, %.6f)) / %.6f, to %.1e\n", mx, my, scale, worst);
    CHECK_MSG(worst < 1e-6, "the 12-tap set is not the talk's shifted and scaled: off by %.3g", worst);
}

/* ---- textures ----------------------------------------------------------------------------- */

/* Outer normal map: a dome of radius SPOT_TEXELS at the map's centre, tilting from the normal to
 * 100 degrees (below the horizon, so N.L is exactly 0 around the spot, where 8 bits of a
 * horizontal normal's z would leave a faint light everywhere), radial, so the map is symmetric
 * about the centre: any light it makes is centred there. */
static void dome_texel(double u, double v, const void *user, float rgba[4])
{
    (void)user;
    double dx = (u - 0.5) * TEX, dy = (v - 0.5) * TEX, rho = hypot(dx, dy);
    double th = (100.0 * PI / 180.0) * fmin(rho / SPOT_TEXELS, 1.0);
    double cx = rho > 0 ? dx / rho : 0, cy = rho > 0 ? dy / rho : 0;
    double n[3] = {cx * sin(th), cy * sin(th), cos(th)};
    for (int c = 0; c < 3; ++c) rgba[c] = (float)(0.5 * (n[c] + 1.0));
    rgba[3] = 1.0f;
}

/* Inner base map: a white spot on black, a cosine bump of radius SPOT_TEXELS at the centre. */
static void spot_texel(double u, double v, const void *user, float rgba[4])
{
    (void)user;
    double rho = hypot((u - 0.5) * TEX, (v - 0.5) * TEX);
    float b = rho < SPOT_TEXELS ? (float)(0.5 + 0.5 * cos(PI * rho / SPOT_TEXELS)) : 0.0f;
    rgba[0] = rgba[1] = rgba[2] = b;
    rgba[3] = 1.0f;
}

/* ---- centroids ---------------------------------------------------------------------------- */

/* Centroid of the red channel in pixels from the image's centre (texel centres at i + 0.5);
 * var (may be NULL): its variance per axis about that centroid, pixels^2. */
static double centroid_spread(const nacre_image *img, double *dx, double *dy, double var[2])
{
    double w = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            double r = img->rgba[4 * ((size_t)y * img->width + x)];
            if (!(r > 0)) continue;
            double px = x + 0.5, py = y + 0.5;
            w += r, sx += r * px, sy += r * py, sxx += r * px * px, syy += r * py * py;
        }
    *dx = w > 0 ? sx / w - 0.5 * img->width : NAN;
    *dy = w > 0 ? sy / w - 0.5 * img->height : NAN;
    if (var) {
        var[0] = w > 0 ? sxx / w - (sx / w) * (sx / w) : NAN;
        var[1] = w > 0 ? syy / w - (sy / w) * (sy / w) : NAN;
    }
    return w;
}

static double centroid_offset(const nacre_image *img, double *dx, double *dy)
{
    return centroid_spread(img, dx, dy, NULL);
}

static nacre_material *stack(int layers, int taps, nacre_lighting mode)
{
    nacre_material *m = nacre_material_create_default(layers);
    m->lighting = mode;
    m->taps = taps;
    m->lightmap_size = TEX;
    m->specular_strength = 0;
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    for (int c = 0; c < 3; ++c) m->blur_per_depth[c] = BLUR_PER_DEPTH;
    /* Far beyond the stack's depth: mu^e = 1, so the view attenuation weighs no pixel more. */
    m->view_falloff_m = 1e3f;
    for (int k = 0; k < layers; ++k) {
        nacre_layer *l = &m->layers[k];
        l->opacity = k == layers - 1 ? 1.0f : 0.0f;
        float c = k == layers - 1 ? 1.0f : 0.0f; /* only the deepest layer shows */
        l->base_color[0] = l->base_color[1] = l->base_color[2] = c;
    }
    return m;
}

/* Head-on view of the plane's centre with the light along its normal. */
static nacre_frame_desc head_on(void)
{
    nacre_frame_desc f = {.camera = {.distance = CAM_DIST_M, .fov_deg = CAM_FOV_DEG}, .light_count = 1};
    f.lights[0] = (nacre_light){.type = NACRE_LIGHT_DIRECTIONAL, .direction = {0, 0, 1}, .color = {1, 1, 1}, .intensity = 1};
    return f;
}

/* Texels of a TEX-wide map per image pixel at the plane (fronto-parallel, so the map is linear). */
static double texels_per_pixel(void)
{
    double m_per_px = 2.0 * CAM_DIST_M * tan(0.5 * CAM_FOV_DEG * PI / 180.0) / IMG;
    return m_per_px / PLANE_M * TEX;
}

/* ---- (b) light-map propagation ------------------------------------------------------------ */

/* stretch: the mesh's metres per UV along u over along v (its sigma in texels along u is the
 * step's over stretch); var_tol: of the predicted variance. */
static void lightmap_spot(nacre_context *ctx, const nacre_mesh *plane, const char *dome, nacre_propagation prop,
                          double step, double stretch, double var_tol)
{
    const int layers = STEPS + 1;
    const nacre_frame_desc f = head_on();
    const bool pyr = prop == NACRE_PROPAGATION_PYRAMID, gauss = prop == NACRE_PROPAGATION_GAUSSIAN || pyr;
    const char *label = pyr ? "f" : gauss ? "e" : "b";
    for (int t = pyr ? TAP_SETS - 1 : 0; t < TAP_SETS; ++t) { /* the pyramid reads no taps */
        nacre_material *m = stack(layers, TAPS[t], NACRE_LIGHTING_LIGHTMAP);
        m->propagation = prop;
        m->layers[0].normal_path = rt_strdup(dome);
        const float d = (float)(step / TEX * PLANE_M / BLUR_PER_DEPTH);
        for (int k = 1; k < layers; ++k) m->layers[k].depth_m = d;
        nacre_image img;
        nacre_renderer *r = NULL;
        if (!rt_render(ctx, m, plane, 16, 16, NACRE_PATH_AUTO, &f, &img, &r)) {
            CHECK(0);
            nacre_material_destroy(m);
            continue;
        }
        nacre_image_free(&img);
        double worst = 0, last = 0, first_w = 0, last_w = 0, var0[2] = {0, 0}, var_err = 0;
        int worst_k = 0;
        for (int k = 0; k < layers; ++k) {
            nacre_image lm;
            nacre_error err = {0};
            if (nacre_renderer_read_lightmap(r, k, &lm, &err) != NACRE_OK) {
                CHECK_MSG(0, "light map %d: %s", k, err.message);
                break;
            }
            double dx, dy, var[2], w = centroid_spread(&lm, &dx, &dy, var), off = hypot(dx, dy);
            if (k == 0) first_w = w, var0[0] = var[0], var0[1] = var[1];
            /* sigma = r/2 texels a step; taps 1 is the centre alone (but for the pyramid) */
            for (int a = 0; a < 2; ++a) {
                double s = 0.5 * step / (a == 0 ? stretch : 1.0), want = TAPS[t] == 1 && !pyr ? 0 : k * s * s;
                var_err = fmax(var_err, fabs((var[a] - var0[a]) - want) / (var0[a] + want));
            }
            last_w = w;
            if (!(off <= worst)) worst = off, worst_k = k;
            last = off;
            nacre_image_free(&lm);
        }
        printf("(%s) lightmap %2d taps, steps of %g texels, stretch %g: centroid off by %.4f texels after %d steps, at "
               "most %.4f (layer %d)",
               label, TAPS[t], step, stretch, last, STEPS, worst, worst_k);
        if (gauss) printf(", variance off by %.4f of the predicted", var_err);
        printf("\n");
        /* The spot is there and its light is kept (clear layers, tint 1: the blur preserves it). */
        CHECK_MSG(first_w > 10 && fabs(last_w / first_w - 1) < 0.02, "%d taps: light %.3g in layer 0, %.3g in layer %d",
                  TAPS[t], first_w, last_w, layers - 1);
        CHECK_MSG(worst <= DRIFT_TOL, "%d taps: the light map's centroid moved %.4f texels (layer %d), tol %g",
                  TAPS[t], worst, worst_k, DRIFT_TOL);
        if (gauss)
            CHECK_MSG(var_err <= var_tol, "%d taps: the variance is off by %.4f of the predicted, tol %g", TAPS[t],
                      var_err, var_tol);
        nacre_renderer_destroy(r);
        nacre_material_destroy(m);
    }
}

static void test_lightmap_spot(nacre_context *ctx, const nacre_mesh *plane, const char *dome)
{
    lightmap_spot(ctx, plane, dome, NACRE_PROPAGATION_DISC, STEP_TEXELS, 1, VAR_TOL);
}

static void test_gaussian_spot(nacre_context *ctx, const nacre_mesh *plane, const char *dome)
{
    lightmap_spot(ctx, plane, dome, NACRE_PROPAGATION_GAUSSIAN, STEP_TEXELS, 1, VAR_TOL);
}

static void test_pyramid_spot(nacre_context *ctx, const nacre_mesh *plane, const char *dome)
{
    lightmap_spot(ctx, plane, dome, NACRE_PROPAGATION_PYRAMID, STEP_TEXELS, 1, VAR_TOL);
    lightmap_spot(ctx, plane, dome, NACRE_PROPAGATION_PYRAMID, 3 * STEP_TEXELS, 1, VAR_TOL);
}

/* (g) The plane stretched 2x along u (0.4 m per UV; its UV density uniform, so the mean
 * density, not the stretch map, carries it): sigma 1.5 texels along u, 3 along v, 4x apart in
 * variance, so the pyramid's level follows u and a comb of 7 reads along v adds the rest.
 * Measured: the variance within 0.8% of the predicted per axis (0.5% at 1.5x; 0.5% and 1.1%
 * at 3x and 4x, past 2.5x where the comb is capped at 8 reads), the centroid within 0.001
 * texels. */
static void test_pyramid_stretched_spot(nacre_context *ctx, const nacre_mesh *plane, const char *dome)
{
    nacre_mesh wide = *plane;
    wide.vertices = malloc(sizeof *wide.vertices * plane->vertex_count);
    if (!wide.vertices) {
        CHECK(0);
        return;
    }
    const float k = 2;
    for (uint32_t i = 0; i < plane->vertex_count; ++i) {
        wide.vertices[i] = plane->vertices[i];
        wide.vertices[i].position[0] *= k;
        wide.vertices[i].uv_density[0] *= k;
        wide.vertices[i].lm_density[0] *= k;
    }
    wide.uv_density_mean[0] *= k;
    wide.bounds_min[0] *= k, wide.bounds_max[0] *= k;
    lightmap_spot(ctx, &wide, dome, NACRE_PROPAGATION_PYRAMID, 3 * STEP_TEXELS, k, ANISO_VAR_TOL);
    free(wide.vertices);
}

/* ---- (c) the optimized modes, (d) the base blur ------------------------------------------- */

/* The cumulative radius of STEPS propagation steps, in metres. */
static double deep_radius_m(void) { return STEP_TEXELS * sqrt((double)STEPS) / TEX * PLANE_M; }

static void check_image(const char *what, int taps, const nacre_image *img, double min_weight)
{
    double dx, dy, w = centroid_offset(img, &dx, &dy), off = hypot(dx, dy) * texels_per_pixel();
    printf("(%s) %2d taps: centroid off by %.4f texels (%.4f %.4f)\n", what, taps, off, dx * texels_per_pixel(), dy * texels_per_pixel());
    CHECK_MSG(w > min_weight, "%s %d taps: too little light in the image (%.3g)", what, taps, w);
    CHECK_MSG(off <= DRIFT_TOL, "%s %d taps: the image's centroid moved %.4f texels, tol %g", what, taps, off, DRIFT_TOL);
}

static void test_inner_light_spot(nacre_context *ctx, const nacre_mesh *plane, const char *dome)
{
    const nacre_frame_desc f = head_on();
    const nacre_lighting modes[2] = {NACRE_LIGHTING_NORMAL_TAPS, NACRE_LIGHTING_BLURRED_NORMAL};
    for (int mi = 0; mi < 2; ++mi)
        for (int t = 0; t < TAP_SETS; ++t) {
            nacre_material *m = stack(2, TAPS[t], modes[mi]);
            m->layers[0].normal_path = rt_strdup(dome);
            m->layers[1].depth_m = (float)(deep_radius_m() / BLUR_PER_DEPTH);
            nacre_image img;
            if (rt_render(ctx, m, plane, IMG, IMG, NACRE_PATH_AUTO, &f, &img, NULL)) {
                check_image(mi == 0 ? "c normal-taps" : "c blurred-normal", TAPS[t], &img, 10);
                nacre_image_free(&img);
            } else {
                CHECK(0);
            }
            nacre_material_destroy(m);
        }
}

static void test_base_spot(nacre_context *ctx, const nacre_mesh *plane, const char *spot)
{
    const nacre_frame_desc f = head_on();
    for (int t = 0; t < TAP_SETS; ++t) {
        nacre_material *m = stack(2, TAPS[t], NACRE_LIGHTING_BLURRED_NORMAL);
        nacre_layer *inner = &m->layers[1];
        inner->base_source = NACRE_SOURCE_MAP;
        inner->base_path = rt_strdup(spot);
        /* The base blur's radius is blur * distance travelled (head-on: the depth). */
        for (int c = 0; c < 3; ++c) inner->blur[c] = 1000.0f, m->blur_per_depth[c] = 1.0f;
        inner->depth_m = (float)(deep_radius_m() / inner->blur[0]);
        nacre_image img;
        if (rt_render(ctx, m, plane, IMG, IMG, NACRE_PATH_AUTO, &f, &img, NULL)) {
            check_image("d base blur", TAPS[t], &img, 10);
            nacre_image_free(&img);
        } else {
            CHECK(0);
        }
        nacre_material_destroy(m);
    }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_drift");
    NT_RUN(test_tap_sets);
    nacre_context *ctx = rt_context_create();
    nacre_mesh *plane = NULL;
    nacre_error err = {0};
    char dome[1024], spot[1024];
    rt_scratch(dome, sizeof dome, "drift_dome_normal.png");
    rt_scratch(spot, sizeof spot, "drift_spot_base.png");
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    CHECK(rt_write_texture(dome, TEX, TEX, true, dome_texel, NULL));
    CHECK(rt_write_texture(spot, TEX, TEX, false, spot_texel, NULL));
    if (plane) {
        NT_RUN_WITH(test_lightmap_spot, ctx, plane, dome);
        NT_RUN_WITH(test_gaussian_spot, ctx, plane, dome);
        NT_RUN_WITH(test_pyramid_spot, ctx, plane, dome);
        NT_RUN_WITH(test_pyramid_stretched_spot, ctx, plane, dome);
        NT_RUN_WITH(test_inner_light_spot, ctx, plane, dome);
        NT_RUN_WITH(test_base_spot, ctx, plane, spot);
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_render_drift");
}
