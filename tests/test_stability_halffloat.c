/* Half-float light maps through 64 propagation steps: the relative error of each of the 64
 * light maps in rgba16f against the same stack in rgba32f, and the final images, for a gently
 * attenuating stack (the light stays well inside the half range) and a stiff one (opacity 0.5 per
 * layer: the light falls by 2^-63, through the half-float subnormals to zero). The curve is
 * printed; docs/stability.md has it and the format choice it supports. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "test_stability_util.h"
#include "testlib.h"

/* Bounds per stack, measured on lavapipe (docs/stability.md) with about 2x margin: the worst
 * texel's relative error in any light map above 1e-3 of its peak, the deepest map's mean
 * relative error, its growth over layer 0's (about 1.8 with the stochastically rounded stores of
 * propagate.comp; the device's round-toward-zero stores made it 63), and the final image's
 * max |half - float|. */
typedef struct bounds {
    double layer_max, deepest_mean, growth, image;
} bounds;
static const bounds GENTLE = {8e-3, 1.3e-3, 3.0, 2e-3};
static const bounds CLEAR = {9e-3, 1.3e-3, 3.0, 6e-3};
static const bounds STIFF = {INFINITY, INFINITY, INFINITY, 2e-3}; /* the maps underflow by design */

static const double TAU = 6.283185307179586;

static void bump_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    double x = 0.6 * sin(TAU * 3 * u), y = 0.6 * cos(TAU * 2 * v), z = 1.0, l = sqrt(x * x + y * y + z * z);
    p[0] = (float)(0.5 + 0.5 * x / l), p[1] = (float)(0.5 + 0.5 * y / l), p[2] = (float)(0.5 + 0.5 * z / l);
    p[3] = 1;
}

typedef struct layer_err {
    double max_rel, mean_rel; /* over covered texels whose float value is above 1e-3 of the map's peak */
    double bias;              /* mean signed relative error (half - float) / float */
    double peak;              /* the float map's largest channel */
    size_t zero_half;         /* texels the float map holds above 0 and the half map flushes to 0 */
} layer_err;

static layer_err compare(const nacre_image *h, const nacre_image *f)
{
    layer_err e = {0};
    size_t n = (size_t)f->width * f->height, count = 0;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) e.peak = fmax(e.peak, f->rgba[4 * i + c]);
    double sum = 0, signed_sum = 0;
    for (size_t i = 0; i < n; ++i) {
        if (!(f->rgba[4 * i + 3] > 0.5f)) continue;
        for (int c = 0; c < 3; ++c) {
            double fv = f->rgba[4 * i + c], hv = h->rgba[4 * i + c];
            if (fv > 0 && hv == 0) e.zero_half++;
            if (!(fv > 1e-3 * e.peak) || !(fv > 0)) continue;
            double r = fabs(hv - fv) / fv;
            e.max_rel = fmax(e.max_rel, r);
            sum += r;
            signed_sum += (hv - fv) / fv;
            count++;
        }
    }
    e.mean_rel = count ? sum / (double)count : 0;
    e.bias = count ? signed_sum / (double)count : 0;
    return e;
}

/* 64 layers 0.5 mm apart, blur 1, each attenuating the light by (1 - opacity) x tint. */
static nacre_material *stack(const char *normal, float opacity, float tint)
{
    nacre_material *m = nacre_material_create_default(NACRE_MAX_LAYERS);
    m->lightmap_size = 64;
    m->taps = 12;
    m->layers[0].normal_path = rt_strdup(normal);
    for (int k = 0; k < m->layer_count; ++k) {
        nacre_layer *l = &m->layers[k];
        l->depth_m = k ? 0.0005f : 0.0f;
        l->opacity = k == m->layer_count - 1 ? 1.0f : opacity;
        l->tint[0] = 1.0f, l->tint[1] = tint, l->tint[2] = tint * tint;
        l->base_color[0] = 0.9f, l->base_color[1] = 0.6f, l->base_color[2] = 0.4f;
    }
    return m;
}

static void study(nacre_context *ctx, const nacre_mesh *mesh, nacre_material *m, const char *name, const bounds *b)
{
    nacre_frame_desc fr = {.camera = {.pitch_deg = 30}, .light_count = 2};
    fr.lights[0] = rt_dir_light(20, 50, 1.0f, 1, 1, 1);
    fr.lights[1] = rt_dir_light(-60, 20, 0.5f, 1, 0.8f, 0.6f);
    static nacre_image half_lm[NACRE_MAX_LAYERS], float_lm[NACRE_MAX_LAYERS];
    st_frame fh, ff;
    char label[96];
    snprintf(label, sizeof label, "%s, rgba16f", name);
    bool ok = st_render(ctx, m, mesh, &(st_opts){.frame = &fr, .keep_lightmaps = true, .lm = half_lm}, label, &fh);
    snprintf(label, sizeof label, "%s, rgba32f", name);
    ok = st_render(ctx, m, mesh,
                   &(st_opts){.frame = &fr, .precision = NACRE_LIGHTMAP_FLOAT, .keep_lightmaps = true, .lm = float_lm},
                   label, &ff) && ok;
    if (!ok) return;
    printf("%s: relative error of each light map, rgba16f against rgba32f\n", name);
    printf("  layer  max rel     mean rel    mean signed  float peak   flushed to 0\n");
    double worst_max = 0;
    layer_err first = {0}, last = {0};
    for (int k = 0; k < m->layer_count; ++k) {
        layer_err e = compare(&half_lm[k], &float_lm[k]);
        if (k < 4 || k % 8 == 7 || k == m->layer_count - 1)
            printf("  %5d  %.3e   %.3e   %+.3e   %.3e    %zu\n", k, e.max_rel, e.mean_rel, e.bias, e.peak, e.zero_half);
        if (e.peak > 1e-3) worst_max = fmax(worst_max, e.max_rel);
        if (k == 0) first = e;
        last = e;
        nacre_image_free(&half_lm[k]);
        nacre_image_free(&float_lm[k]);
    }
    st_diff d = st_image_diff(&fh.img, &ff.img);
    printf("  final image: max |half - float| %.2e, RMSE %.2e\n", d.max_abs, d.rmse);
    CHECK_MSG(d.max_abs < b->image, "%s: the half-float image differs by %.3g", name, d.max_abs);
    CHECK_MSG(worst_max < b->layer_max, "%s: a light map's relative error reaches %.3g", name, worst_max);
    CHECK_MSG(last.mean_rel < b->deepest_mean, "%s: the deepest light map's mean error is %.3g", name, last.mean_rel);
    CHECK_MSG(last.mean_rel < b->growth * first.mean_rel,
              "%s: the error grows from %.3g (layer 0) to %.3g (layer %d): biased rounding?", name, first.mean_rel,
              last.mean_rel, m->layer_count - 1);
    st_frame_free(&fh);
    st_frame_free(&ff);
}

/* The final image's half-vs-float difference against the layer count, for clear stacks (the
 * worst case above): the figure the format choice in docs/stability.md rests on. */
static void image_curve(nacre_context *ctx, const nacre_mesh *mesh, const char *normal)
{
    printf("clear stacks, final image rgba16f vs rgba32f light maps:\n  layers  max |diff|  RMSE\n");
    nacre_frame_desc fr = {.camera = {.pitch_deg = 30}, .light_count = 2};
    fr.lights[0] = rt_dir_light(20, 50, 1.0f, 1, 1, 1);
    fr.lights[1] = rt_dir_light(-60, 20, 0.5f, 1, 0.8f, 0.6f);
    for (int n = 2; n <= NACRE_MAX_LAYERS; n *= 2) {
        nacre_material *m = stack(normal, 0.0f, 1.0f);
        m->layer_count = n;
        m->layers[n - 1].opacity = 1.0f;
        st_frame fh, ff;
        bool ok = st_render(ctx, m, mesh, &(st_opts){.frame = &fr}, "clear stack, half", &fh);
        ok = st_render(ctx, m, mesh, &(st_opts){.frame = &fr, .precision = NACRE_LIGHTMAP_FLOAT}, "clear stack, float",
                       &ff) && ok;
        if (ok) {
            st_diff d = st_image_diff(&fh.img, &ff.img);
            printf("  %6d  %.2e    %.2e\n", n, d.max_abs, d.rmse);
            st_frame_free(&fh);
            st_frame_free(&ff);
        }
        nacre_material_destroy(m);
    }
}

/* study() on a 64-layer stack (see stack()). */
static void study_stack(nacre_context *ctx, const nacre_mesh *mesh, const char *normal, float opacity, float tint,
                        const char *name, const bounds *b)
{
    nacre_material *m = stack(normal, opacity, tint);
    study(ctx, mesh, m, name, b);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_stability_halffloat");
    nacre_context *ctx = rt_context_create();
    nacre_mesh *plane = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, NULL) == NACRE_OK);
    char normal[2048];
    rt_scratch(normal, sizeof normal, "stab_half_bump.png");
    CHECK(rt_write_texture(normal, 64, 64, true, bump_texel, NULL));
    if (plane) {
        /* Gentle: 2 % opacity and a 0.97 tint per layer; the deepest map still holds ~0.1 of L0. */
        NT_CASE("gentle", study_stack(ctx, plane, normal, 0.02f, 0.97f, "gentle stack (opacity 0.02, tint 0.97)", &GENTLE));
        /* Clear: 63 clear layers over an opaque one; the deepest light map carries most of the
         * image at this view, so its error shows. */
        NT_CASE("clear", study_stack(ctx, plane, normal, 0.0f, 1.0f, "clear stack (opacity 0)", &CLEAR));
        /* Stiff: half the light stops at every layer. */
        NT_CASE("stiff", study_stack(ctx, plane, normal, 0.5f, 1.0f, "stiff stack (opacity 0.5)", &STIFF));
        NT_RUN_WITH(image_curve, ctx, plane, normal);
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_stability_halffloat");
}
