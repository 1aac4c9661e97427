/* Interreflection (material key `interreflection`, docs/technique.md section 5.1), on lavapipe and
 * on the CPU reference (nacre/ref.h):
 *  (a) known answer: uniform constant sheets on the plane, seen face on, flat normals, ambient 0,
 *      one light along the normal, the view falloff out of the way (view_falloff 1 km, so
 *      mu^e_k = 1): every pixel equals E times the stack's reflectance from the adding equations,
 *      taken bottom up here (the shader takes them top down):
 *          R_L = 0,  R_k = r_k + (1 - alpha_k)^2 tau_k R_{k+1} / (1 - r_k R_{k+1}),  r_k = alpha_k B_k
 *      two and eight layers, alphas 0 to 1, coloured bases and tints, all three lighting modes;
 *      with the key off, the same scene equals the single-scattering sum (the talk's form);
 *  (b) stability: 64 white layers (B = 1) at alpha 0.5 and 1, where 1 - r P -> 0 for alpha 1:
 *      finite everywhere, face on equal to the closed form (R_64 = 64 r / (1 + 63 r) for
 *      r = 1 - alpha = 0.5, and 1), and at grazing views (80 and 86 degrees, the default view
 *      falloff) finite and in [0, 1]. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "nacre/ref.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 32
#define COUNT(a) (sizeof(a) / sizeof *(a))
/* rgba16f output and half-float light maps (8 propagations): rel 4e-3 plus an absolute floor. */
#define REL_TOL 4e-3
#define ABS_TOL 1e-3

static const nacre_lighting MODES[3] = {NACRE_LIGHTING_LIGHTMAP, NACRE_LIGHTING_NORMAL_TAPS,
                                        NACRE_LIGHTING_BLURRED_NORMAL};

typedef struct stack {
    const char *name;
    int n;
    float alpha[8];
    float base[8][3]; /* linear */
    float tint[8][3]; /* linear; 0 0 0 means 1 1 1 */
} stack;

static const stack STACKS[] = {
    {"two-white-half", 2, {0.5f, 0.5f}, {{1, 1, 1}, {1, 1, 1}}, {{0}}},
    {"two-white-half-opaque", 2, {0.5f, 1}, {{1, 1, 1}, {1, 1, 1}}, {{0}}},
    {"two-coloured", 2, {0.25f, 1}, {{0.9f, 0.5f, 0.2f}, {0.3f, 0.8f, 0.6f}}, {{0.8f, 0.9f, 0.5f}}},
    {"two-clear-top", 2, {0, 0.7f}, {{1, 0, 1}, {0.6f, 0.7f, 0.9f}}, {{0}}},
    {"two-opaque-top", 2, {1, 0.5f}, {{0.7f, 0.6f, 0.5f}, {1, 1, 1}}, {{0}}},
    {"eight-mixed", 8, {0.5f, 0.3f, 0, 0.8f, 0.5f, 1, 0.4f, 0.6f},
     {{0.9f, 0.8f, 0.7f}, {0.5f, 0.9f, 0.4f}, {1, 1, 1}, {0.95f, 0.6f, 0.3f}, {0.8f, 0.8f, 1},
      {0.2f, 0.4f, 0.9f}, {1, 1, 1}, {1, 1, 1}},
     {{0.9f, 0.95f, 1}, {0}, {0.7f, 0.8f, 0.9f}, {0}, {0.6f, 0.9f, 0.8f}}},
    {"eight-white", 8, {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 1},
     {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}, {{0}}},
};

static double tint_of(const stack *s, int k, int c)
{
    const float *t = s->tint[k];
    return t[0] == 0 && t[1] == 0 && t[2] == 0 ? 1.0 : t[c];
}

/* The adding equations, bottom up: the stack's reflectance for light from above, channel c. */
static double adding(const stack *s, int c)
{
    double R = 0;
    for (int k = s->n - 1; k >= 0; --k) {
        double a = s->alpha[k], r = a * s->base[k][c], t = 1 - a;
        R = r + t * t * tint_of(s, k, c) * R / (1 - r * R);
    }
    return R;
}

/* One scattering per layer (nacre off): sum_k T_k alpha_k B_k E_k, E_k = prod (1 - alpha_j) tau_j. */
static double single(const stack *s, int c)
{
    double sum = 0, T = 1, E = 1;
    for (int k = 0; k < s->n; ++k) {
        sum += T * s->alpha[k] * s->base[k][c] * E;
        T *= 1 - s->alpha[k];
        E *= (1 - s->alpha[k]) * tint_of(s, k, c);
    }
    return sum;
}

static nacre_material *material_of(const float *alpha, const float (*base)[3], const stack *s, int n, bool on)
{
    nacre_material *m = nacre_material_create_default(n);
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    m->specular_strength = 0;
    m->lightmap_size = 64;
    m->interreflection = on;
    for (int k = 0; k < n; ++k) {
        nacre_layer *l = &m->layers[k];
        l->opacity = alpha[k];
        memcpy(l->base_color, base[k], sizeof l->base_color);
        for (int c = 0; c < 3; ++c) l->tint[c] = s ? (float)tint_of(s, k, c) : 1.0f;
        l->depth_m = k ? 5e-4f : 0;
    }
    return m;
}

/* The light along the plane's normal (+z, facing the default camera). */
static nacre_frame_desc frame_at(float yaw)
{
    nacre_frame_desc f = {.camera = {.yaw_deg = yaw, .pitch_deg = 0}, .light_count = 1};
    f.lights[0] = rt_dir_light(0, 0, 1, 1, 1, 1);
    return f;
}

static double light_on_normal(const nacre_frame_desc *f) { return fmax(f->lights[0].direction[2], 0.0); }

typedef struct check {
    size_t covered, bad, nonfinite;
    double worst, lo, hi;
} check;

/* Every covered pixel against `want` (NULL: only finite and in [lo, hi]). */
static check compare(const nacre_image *img, const double want[3])
{
    check r = {0, 0, 0, 0, INFINITY, -INFINITY};
    for (size_t i = 0; i < (size_t)img->width * img->height; ++i) {
        const float *p = img->rgba + 4 * i;
        if (!(p[3] > 0.5f)) continue;
        r.covered++;
        for (int c = 0; c < 3; ++c) {
            if (!isfinite(p[c])) {
                r.nonfinite++;
                continue;
            }
            r.lo = fmin(r.lo, p[c]), r.hi = fmax(r.hi, p[c]);
            if (!want) continue;
            double d = fabs(p[c] - want[c]);
            if (!(d <= REL_TOL * want[c] + ABS_TOL)) r.bad++;
            r.worst = fmax(r.worst, d);
        }
    }
    return r;
}

/* Renders on the GPU and on the reference; false when either failed. */
static bool render_both(nacre_context *ctx, const nacre_material *m, const nacre_mesh *plane, const nacre_frame_desc *f,
                        nacre_image *gpu, nacre_image *ref)
{
    if (!rt_render(ctx, m, plane, SIZE, SIZE, NACRE_PATH_AUTO, f, gpu, NULL)) return false;
    nacre_error err = {0};
    nacre_ref_desc d = {.material = m, .mesh = plane, .width = SIZE, .height = SIZE, .frame = *f,
                        .tolerance = 1e-3, .lightmap_size = m->lightmap_size};
    if (nacre_ref_render(&d, ref, &err) != NACRE_OK) {
        fprintf(stderr, "reference: %s\n", err.message);
        nacre_image_free(gpu);
        return false;
    }
    return true;
}

static void expect_image(const char *what, const char *who, const nacre_image *img, const double want[3])
{
    check r = compare(img, want);
    printf("  %-22s %-14s %-3s want (%.5f %.5f %.5f)  max err %.2e over %zu px\n", what, "", who, want[0], want[1],
           want[2], r.worst, r.covered);
    CHECK_MSG(r.covered > (size_t)SIZE * SIZE / 2, "%s %s: only %zu px covered", what, who, r.covered);
    CHECK_MSG(r.nonfinite == 0 && r.bad == 0, "%s %s: %zu channels off the closed form by more than rel %g + %g, %zu non-finite",
              what, who, r.bad, REL_TOL, ABS_TOL, r.nonfinite);
}

/* ---- (a) known answers ------------------------------------------------------------------ */

static void test_known(nacre_context *ctx, const nacre_mesh *plane, const stack *s)
{
    double on[3], off[3];
    nacre_frame_desc f = frame_at(0);
    const double E = light_on_normal(&f);
    CHECK_MSG(fabs(E - 1) < 1e-6, "the light is not along the normal (N.L = %g)", E);
    for (int c = 0; c < 3; ++c) on[c] = E * adding(s, c), off[c] = E * single(s, c);
    for (int mi = 0; mi < 3; ++mi) {
        printf("(a) %s, %s\n", s->name, rt_mode_name(MODES[mi]));
        for (int ir = 1; ir >= 0; --ir) {
            /* The key off once per stack is enough to show the talk's form is kept. */
            if (!ir && mi > 0) continue;
            nacre_material *m = material_of(s->alpha, s->base, s, s->n, ir);
            m->view_falloff_m = 1000; /* mu^e_k = mu^(5e-7) = 1 to float precision */
            m->lighting = MODES[mi];
            nacre_image gpu, ref;
            if (render_both(ctx, m, plane, &f, &gpu, &ref)) {
                expect_image(ir ? "on" : "off", "gpu", &gpu, ir ? on : off);
                expect_image(ir ? "on" : "off", "ref", &ref, ir ? on : off);
                nacre_image_free(&gpu);
                nacre_image_free(&ref);
            } else {
                CHECK_MSG(0, "render of %s failed", s->name);
            }
            nacre_material_destroy(m);
        }
    }
}

/* Light bounces when a partly opaque layer, with no opaque one above it, has a reflecting layer
 * below it. */
static bool can_bounce(const stack *s)
{
    for (int j = 0; j < s->n && s->alpha[j] < 1; ++j)
        for (int k = j + 1; k < s->n && s->alpha[j] > 0; ++k)
            if (s->alpha[k] > 0) return true;
    return false;
}

/* The stacks that can bounce must tell the two forms apart, else (a) could not see a shader that
 * ignores the key; those that cannot must agree (the bounce adds nothing there). */
static void test_cases_distinguish(void)
{
    for (size_t i = 0; i < COUNT(STACKS); ++i) {
        const stack *s = &STACKS[i];
        double gap = 0;
        for (int c = 0; c < 3; ++c) gap = fmax(gap, fabs(adding(s, c) - single(s, c)));
        printf("  %-22s adding %.5f single %.5f (green)\n", s->name, adding(s, 1), single(s, 1));
        if (can_bounce(s)) CHECK_MSG(gap > 5 * (REL_TOL + ABS_TOL), "%s: the forms differ by only %g", s->name, gap);
        else CHECK_MSG(gap < 1e-12, "%s: nothing can bounce, yet the forms differ by %g", s->name, gap);
    }
}

/* ---- (b) stability ---------------------------------------------------------------------- */

static void test_deep_white(nacre_context *ctx, const nacre_mesh *plane, float alpha)
{
    float a[NACRE_MAX_LAYERS], b[NACRE_MAX_LAYERS][3];
    for (int k = 0; k < NACRE_MAX_LAYERS; ++k) a[k] = alpha, b[k][0] = b[k][1] = b[k][2] = 1;
    const double r = alpha, R = alpha >= 1 ? 1.0 : NACRE_MAX_LAYERS * r / (1 + (NACRE_MAX_LAYERS - 1) * r);
    const float views[3] = {0, 80, 86};
    for (int v = 0; v < 3; ++v) {
        nacre_material *m = material_of(a, (const float(*)[3])b, NULL, NACRE_MAX_LAYERS, true);
        if (v == 0) m->view_falloff_m = 1000; /* face on: the closed form */
        nacre_frame_desc f = frame_at(views[v]);
        nacre_image gpu, ref;
        if (!render_both(ctx, m, plane, &f, &gpu, &ref)) {
            CHECK_MSG(0, "render failed");
            nacre_material_destroy(m);
            continue;
        }
        const nacre_image *img[2] = {&gpu, &ref};
        for (int i = 0; i < 2; ++i) {
            const char *who = i ? "ref" : "gpu";
            if (v == 0) {
                const double want[3] = {R, R, R};
                char what[64];
                snprintf(what, sizeof what, "64 x alpha %.1f", alpha);
                expect_image(what, who, img[i], want);
                continue;
            }
            check c = compare(img[i], NULL);
            printf("  64 x alpha %.1f at %2.0f deg %s: %zu px in [%.5f, %.5f], %zu non-finite\n", alpha, views[v], who,
                   c.covered, c.lo, c.hi, c.nonfinite);
            CHECK_MSG(c.covered > 0 && c.nonfinite == 0, "%s at %g deg: %zu non-finite", who, views[v], c.nonfinite);
            CHECK_MSG(c.lo >= 0 && c.hi <= 1 + ABS_TOL, "%s at %g deg: values in [%g, %g]", who, views[v], c.lo, c.hi);
        }
        nacre_image_free(&gpu);
        nacre_image_free(&ref);
        nacre_material_destroy(m);
    }
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_interrefl");
    (void)argc;
    NT_RUN(test_cases_distinguish);
    nacre_context *ctx = rt_context_create();
    nacre_error err = {0};
    nacre_mesh *plane = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    for (size_t i = 0; i < COUNT(STACKS) && plane; ++i) {
        char name[96];
        snprintf(name, sizeof name, "test_known/%s", STACKS[i].name);
        NT_CASE(name, test_known(ctx, plane, &STACKS[i]));
    }
    if (plane) {
        NT_CASE("test_deep_white/0.5", test_deep_white(ctx, plane, 0.5f));
        NT_CASE("test_deep_white/1", test_deep_white(ctx, plane, 1.0f));
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_interrefl");
}
