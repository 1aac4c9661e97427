/* Consistency of the layer model. (1) Splitting a clear layer of depth d into two clear layers
 * of depth d/2 changes the image by less than a stated RMSE. (2) A continuous medium of fixed
 * total depth, sliced into more and more layers, converges: the image's distance to the
 * finest slicing falls as the layer count grows (the curve is printed and is in
 * docs/stability.md). (3) Blur scales per channel are three materials in one: channel c of a
 * stack whose blur and blur_per_depth are [r, g, b] triples equals channel c of the same stack
 * with every triple replaced by its c-th value, in the light maps, the base blur and the
 * optimized modes' light. On lavapipe; the split and the channels in all three lighting modes,
 * the slicing in two. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "test_stability_util.h"
#include "testlib.h"

/* Measured on lavapipe (docs/stability.md), bounds with about 2x margin. */
#define BOUND_SPLIT_SAME 0.025     /* RMSE: the clear layer has the outer layer's colour */
#define BOUND_SPLIT_CONTRAST 0.04  /* RMSE: a differently coloured clear layer */
#define BOUND_SPLIT_SQRT2 0.04     /* RMSE: contrast, with the halves' blur scaled by sqrt 2 */
/* Convergence: the error at 31 slices must be this fraction of the error at 2, or less. */
#define CONVERGE_RATIO 0.2
/* Per channel against one radius: the same arithmetic, so equal up to the rgba16f output's
 * rounding (a half ulp is 2.4e-4 at 0.5); the triples must change each channel far more. */
#define BOUND_CHANNEL 1e-3
#define CHANNEL_EFFECT 0.01

static const double TAU = 6.283185307179586;

static char bump_png[2048];

static void bump_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    double x = 0.7 * sin(TAU * 3 * u), y = 0.7 * cos(TAU * 2 * v), z = 1.0, l = sqrt(x * x + y * y + z * z);
    p[0] = (float)(0.5 + 0.5 * x / l), p[1] = (float)(0.5 + 0.5 * y / l), p[2] = (float)(0.5 + 0.5 * z / l);
    p[3] = 1;
}

static void set_rgb(float *c, float r, float g, float b) { c[0] = r, c[1] = g, c[2] = b; }

/* Outer layer (normal map, opacity 0.4), a clear layer of depth d, an opaque backing 1 mm below.
 * split: the clear layer as two of d/2 with the same colour, blur scaled by blur_scale. */
static nacre_material *clear_stack(double d, bool split, const float clear_rgb[3], float blur_scale)
{
    nacre_material *m = nacre_material_create_default(split ? 4 : 3);
    m->lightmap_size = 128;
    nacre_layer *l = m->layers;
    l[0].normal_path = rt_strdup(bump_png);
    l[0].opacity = 0.4f;
    set_rgb(l[0].base_color, 0.8f, 0.5f, 0.4f);
    int n = split ? 2 : 1;
    for (int i = 1; i <= n; ++i) {
        l[i].opacity = 0.0f;
        l[i].depth_m = (float)(d / n);
        for (int c = 0; c < 3; ++c) l[i].blur[c] = split ? blur_scale : 1.0f;
        memcpy(l[i].base_color, clear_rgb, sizeof l[i].base_color);
    }
    nacre_layer *b = &l[n + 1];
    b->depth_m = 0.001f;
    set_rgb(b->base_color, 0.5f, 0.05f, 0.05f);
    return m;
}

static void test_split(nacre_context *ctx, const nacre_mesh *plane)
{
    printf("splitting a clear layer of depth d into two of d/2 (RMSE, max |diff|):\n");
    const float same[3] = {0.8f, 0.5f, 0.4f}, contrast[3] = {0.2f, 0.6f, 0.9f};
    struct {
        const char *name;
        const float *rgb;
        float blur;
        double bound;
    } cases[] = {{"same colour as the outer layer", same, 1.0f, BOUND_SPLIT_SAME},
                 {"contrasting colour", contrast, 1.0f, BOUND_SPLIT_CONTRAST},
                 {"contrasting, halves' blur x sqrt 2", contrast, (float)sqrt(2.0), BOUND_SPLIT_SQRT2}};
    static const double depths[] = {0.0005, 0.002};
    static const float pitches[] = {0, 45, 70};
    for (size_t c = 0; c < sizeof cases / sizeof *cases; ++c)
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
            double t0 = nt_now_s();
            double worst = 0;
            char line[512] = "";
            for (int di = 0; di < 2; ++di)
                for (int pi = 0; pi < 3; ++pi) {
                    nacre_material *a = clear_stack(depths[di], false, cases[c].rgb, 1.0f);
                    nacre_material *b = clear_stack(depths[di], true, cases[c].rgb, cases[c].blur);
                    a->lighting = b->lighting = mode;
                    nacre_frame_desc f = {.camera = {.pitch_deg = pitches[pi]}, .light_count = 1};
                    f.lights[0] = rt_dir_light(30, 50, 1.0f, 1, 1, 1);
                    st_frame fa, fb;
                    bool ok = st_render(ctx, a, plane, &(st_opts){.frame = &f}, "unsplit", &fa);
                    ok = st_render(ctx, b, plane, &(st_opts){.frame = &f}, "split", &fb) && ok;
                    if (ok) {
                        st_diff d = st_image_diff(&fa.img, &fb.img);
                        worst = fmax(worst, d.rmse);
                        size_t len = strlen(line);
                        snprintf(line + len, sizeof line - len, " d=%gmm@%g:%.4f/%.3f", depths[di] * 1e3, pitches[pi],
                                 d.rmse, d.max_abs);
                        st_frame_free(&fa);
                        st_frame_free(&fb);
                    }
                    nacre_material_destroy(a);
                    nacre_material_destroy(b);
                }
            printf("  %-36s %-14s%s (%.1f s)\n", cases[c].name, nacre_lighting_name(mode), line, nt_now_s() - t0);
            CHECK_MSG(worst < cases[c].bound, "split, %s, %s: RMSE %.4f (bound %.3f)", cases[c].name,
                      nacre_lighting_name(mode), worst, cases[c].bound);
        }
}

/* A medium 3 mm deep under a partly clear outer layer, cut into n slices of 3/n mm: each with
 * the opacity that keeps the medium's total at 0.8, the n-th root of its tint, a colour from a
 * gradient at the slice's depth, and blur sqrt(n), so the root-sum-square light radius stays
 * the medium's depth; then an opaque backing at the bottom (depth 0 below the last slice). */
static nacre_material *medium(int n)
{
    const double D = 0.003, A = 0.8;
    nacre_material *m = nacre_material_create_default(n + 2);
    m->lightmap_size = 128;
    nacre_layer *l = m->layers;
    l[0].normal_path = rt_strdup(bump_png);
    l[0].opacity = 0.3f;
    set_rgb(l[0].base_color, 0.9f, 0.8f, 0.7f);
    const double a = 1.0 - pow(1.0 - A, 1.0 / n);
    for (int k = 1; k <= n; ++k) {
        double z = (k - 0.5) / n; /* the slice's middle, as a fraction of the depth */
        nacre_layer *s = &l[k];
        s->depth_m = (float)(D / n);
        s->opacity = (float)a;
        for (int c = 0; c < 3; ++c) s->blur[c] = (float)sqrt((double)n);
        set_rgb(s->tint, 1.0f, (float)pow(0.5, 1.0 / n), (float)pow(0.3, 1.0 / n));
        set_rgb(s->base_color, (float)(0.9 - 0.6 * z), (float)(0.3 + 0.3 * z), (float)(0.2 + 0.6 * z));
    }
    l[n + 1].depth_m = 0.0f;
    set_rgb(l[n + 1].base_color, 0.3f, 0.05f, 0.05f);
    return m;
}

static void test_convergence(nacre_context *ctx, const nacre_mesh *plane)
{
    static const int counts[] = {1, 2, 4, 8, 16, 31, 62};
    const int nc = (int)(sizeof counts / sizeof *counts);
    printf("a 3 mm medium sliced into n layers: RMSE against n = 62 (and max |diff|)\n");
    printf("  %-14s", "mode");
    for (int i = 0; i < nc - 1; ++i) printf("  n=%-13d", counts[i]);
    printf("\n");
    /* Not normal-taps: its composite evaluates the outer normal map at every tap of every layer,
     * unrolled, and on lavapipe compiling that for 64 layers takes minutes (18 layers at 12 taps:
     * 22 s). Its inner light differs from blurred-normal's only in how that map is sampled. */
    static const nacre_lighting modes[] = {NACRE_LIGHTING_LIGHTMAP, NACRE_LIGHTING_BLURRED_NORMAL};
    for (int mi = 0; mi < 2; ++mi) {
        const nacre_lighting mode = modes[mi];
        double t0 = nt_now_s();
        nacre_frame_desc f = {.camera = {.pitch_deg = 45}, .light_count = 1};
        f.lights[0] = rt_dir_light(30, 50, 1.0f, 1, 1, 1);
        st_frame fr[7];
        bool ok[7];
        for (int i = 0; i < nc; ++i) {
            nacre_material *m = medium(counts[i]);
            m->lighting = mode;
            char label[64];
            snprintf(label, sizeof label, "medium n=%d %s", counts[i], nacre_lighting_name(m->lighting));
            ok[i] = st_render(ctx, m, plane, &(st_opts){.frame = &f}, label, &fr[i]);
            nacre_material_destroy(m);
        }
        double rmse[7] = {0};
        printf("  %-14s", nacre_lighting_name(mode));
        for (int i = 0; i < nc - 1; ++i) {
            if (!ok[i] || !ok[nc - 1]) continue;
            st_diff d = st_image_diff(&fr[i].img, &fr[nc - 1].img);
            rmse[i] = d.rmse;
            printf("  %.4f (%.3f)", d.rmse, d.max_abs);
        }
        printf("\n");
        /* Falling with n (a little slack for the half-float round-off), and by 31 slices a
         * fraction of the error of 2. */
        for (int i = 1; i < nc - 1; ++i)
            CHECK_MSG(rmse[i] <= rmse[i - 1] * 1.05 + 1e-4, "%s: the error grows from n=%d (%.4f) to n=%d (%.4f)",
                      nacre_lighting_name(mode), counts[i - 1], rmse[i - 1], counts[i], rmse[i]);
        CHECK_MSG(rmse[5] <= CONVERGE_RATIO * rmse[1], "%s: n=31 is %.4f, n=2 is %.4f: not converging",
                  nacre_lighting_name(mode), rmse[5], rmse[1]);
        for (int i = 0; i < nc; ++i)
            if (ok[i]) st_frame_free(&fr[i]);
        printf("    (%.1f s)\n", nt_now_s() - t0);
    }
}

static char stripes_png[2048];

static void stripes_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    double s = 0.5 + 0.5 * sin(TAU * (6 * u + 2 * v));
    p[0] = (float)(0.2 + 0.7 * s), p[1] = (float)(0.9 - 0.6 * s), p[2] = (float)(0.3 + 0.4 * s * s), p[3] = 1;
}

/* A bumpy, partly clear outer layer over a striped inner layer and an opaque backing, with a
 * blur scale per channel in blur_per_depth and both inner layers (pick < 0), or the pick-th
 * value of each triple for all three channels. */
static nacre_material *channel_stack(int pick)
{
    static const float bpd[3] = {2.5f, 1.0f, 0.4f}, b1[3] = {1.5f, 1.0f, 0.5f}, b2[3] = {2.0f, 1.2f, 0.0f};
    nacre_material *m = nacre_material_create_default(3);
    m->lightmap_size = 128;
    m->specular_strength = 0;
    nacre_layer *l = m->layers;
    l[0].normal_path = rt_strdup(bump_png);
    l[0].opacity = 0.35f;
    set_rgb(l[0].base_color, 0.8f, 0.5f, 0.4f);
    l[1].base_source = NACRE_SOURCE_MAP;
    l[1].base_path = rt_strdup(stripes_png);
    l[1].opacity = 0.5f;
    l[1].depth_m = 0.003f;
    set_rgb(l[1].tint, 1.0f, 0.7f, 0.6f);
    l[2].depth_m = 0.004f;
    set_rgb(l[2].base_color, 0.6f, 0.3f, 0.2f);
    for (int c = 0; c < 3; ++c) {
        int i = pick < 0 ? c : pick;
        m->blur_per_depth[c] = bpd[i], l[1].blur[c] = b1[i], l[2].blur[c] = b2[i];
    }
    return m;
}

/* Largest difference of channel c over the pixels both images cover. */
static double channel_diff(const nacre_image *a, const nacre_image *b, int c)
{
    double worst = 0;
    for (size_t i = 0; i < (size_t)a->width * a->height; ++i) {
        const float *p = a->rgba + 4 * i, *q = b->rgba + 4 * i;
        if (p[3] > 0.5f && q[3] > 0.5f) worst = fmax(worst, fabs((double)p[c] - q[c]));
    }
    return worst;
}

static void test_channels(nacre_context *ctx, const nacre_mesh *plane)
{
    printf("blur per channel against one radius per channel (max |diff| of each channel):\n");
    nacre_frame_desc f = {.camera = {.pitch_deg = 35}, .light_count = 1};
    f.lights[0] = rt_dir_light(30, 50, 1.0f, 1, 1, 1);
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
        st_frame per, one[3];
        memset(&per, 0, sizeof per);
        memset(one, 0, sizeof one);
        bool ok = true;
        nacre_material *m = channel_stack(-1);
        m->lighting = mode;
        ok = st_render(ctx, m, plane, &(st_opts){.frame = &f}, "per channel", &per) && ok;
        nacre_material_destroy(m);
        for (int c = 0; c < 3; ++c) {
            m = channel_stack(c);
            m->lighting = mode;
            ok = st_render(ctx, m, plane, &(st_opts){.frame = &f}, "one radius", &one[c]) && ok;
            nacre_material_destroy(m);
        }
        if (ok) {
            double d[3], effect = 0;
            for (int c = 0; c < 3; ++c) {
                d[c] = channel_diff(&per.img, &one[c].img, c);
                /* The red channel of the per-channel stack against the green-radius stack's. */
                if (c != 1) effect = fmax(effect, channel_diff(&per.img, &one[1].img, c));
            }
            printf("  %-14s r %.2e  g %.2e  b %.2e   (against the green radius in r, b: %.3f)\n",
                   nacre_lighting_name(mode), d[0], d[1], d[2], effect);
            for (int c = 0; c < 3; ++c)
                CHECK_MSG(d[c] <= BOUND_CHANNEL, "%s, channel %d: per channel differs from one radius by %.3g (bound %g)",
                          nacre_lighting_name(mode), c, d[c], BOUND_CHANNEL);
            CHECK_MSG(effect > CHANNEL_EFFECT, "%s: the per-channel radii change red and blue by only %.3g",
                      nacre_lighting_name(mode), effect);
        }
        st_frame_free(&per);
        for (int c = 0; c < 3; ++c) st_frame_free(&one[c]);
    }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_stability_consistency");
    nacre_context *ctx = rt_context_create();
    nacre_mesh *plane = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, NULL) == NACRE_OK);
    rt_scratch(bump_png, sizeof bump_png, "stab_consistency_bump.png");
    CHECK(rt_write_texture(bump_png, 64, 64, true, bump_texel, NULL));
    rt_scratch(stripes_png, sizeof stripes_png, "stab_consistency_stripes.png");
    CHECK(rt_write_texture(stripes_png, 128, 128, false, stripes_texel, NULL));
    if (plane) {
        NT_RUN_WITH(test_split, ctx, plane);
        NT_RUN_WITH(test_convergence, ctx, plane);
        NT_RUN_WITH(test_channels, ctx, plane);
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_stability_consistency");
}
