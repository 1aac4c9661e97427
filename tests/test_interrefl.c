/* Interreflection (material key `interreflection`, docs/technique.md section 5.1), on lavapipe and
 * on the CPU reference (nacre/ref.h):
 *  (a) known answer: uniform constant sheets on the plane, seen face on, flat normals, ambient 0,
 *      one light along the normal, the view falloff out of the way (view_falloff 1 km, so
 *      mu^e_k = 1): every pixel equals E times the stack's reflectance from the adding equations,
 *      taken bottom up here (the shader takes them top down):
 *          R_L = 0,  R_k = r_k + (1 - alpha_k)^2 tau_k R_{k+1} / (1 - r_k R_{k+1}),  r_k = alpha_k B_k
 *      two and eight layers, alphas 0 to 1, coloured bases and tints, all three lighting modes;
 *      with the key off, the same scene equals the single-scattering sum (the talk's form);
 *      stacks with absorbing gaps (`sigma_a`): seen and lit face on, gap k keeps g_k =
 *      exp(-sigma_a,k d_k) each way, the same as a black layer of opacity 1 - g_k there, so
 *      R_{k+1} above is seen as g_{k+1}^2 R_{k+1} and the single sum takes g_k on both T_k and E_k;
 *      stacks with a glowing medium (`glow`, the medium in gap k returning G_k of the light
 *      entering it, seen above the gap, not covered by layer k): the single sum takes G_k times
 *      T and E before gap k beside T_k alpha_k B_k E_k; with the key on it has no closed form and
 *      is checked in (a');
 *  (a') the absorbing and glowing stacks seen and lit obliquely: the GPU against the reference pixel by
 *      pixel (the view's slant path through each gap, the light's straight one), and the absorbing
 *      ones again with scattering gaps (`sigma_s`: glow, absorption, radius derived); and the key in
 *      a file: per unit there, per metre stored, range-checked, summarized, written back;
 *  (b') scattering gaps at the ends of their ranges: finite, bounded (test_scattering_extreme);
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
    float sigma[8][3]; /* sigma_a per metre of gap k's medium (k >= 1); the gaps are 0.5 mm */
    float glow[8][3];  /* the medium's glow above layer k */
} stack;

#define GAP_M 5e-4f

static const stack STACKS[] = {
    {"two-white-half", 2, {0.5f, 0.5f}, {{1, 1, 1}, {1, 1, 1}}, {{0}}, {{0}}, {{0}}},
    {"two-white-half-opaque", 2, {0.5f, 1}, {{1, 1, 1}, {1, 1, 1}}, {{0}}, {{0}}, {{0}}},
    {"two-coloured", 2, {0.25f, 1}, {{0.9f, 0.5f, 0.2f}, {0.3f, 0.8f, 0.6f}}, {{0.8f, 0.9f, 0.5f}}, {{0}}, {{0}}},
    {"two-clear-top", 2, {0, 0.7f}, {{1, 0, 1}, {0.6f, 0.7f, 0.9f}}, {{0}}, {{0}}, {{0}}},
    {"two-opaque-top", 2, {1, 0.5f}, {{0.7f, 0.6f, 0.5f}, {1, 1, 1}}, {{0}}, {{0}}, {{0}}},
    {"eight-mixed", 8, {0.5f, 0.3f, 0, 0.8f, 0.5f, 1, 0.4f, 0.6f},
     {{0.9f, 0.8f, 0.7f}, {0.5f, 0.9f, 0.4f}, {1, 1, 1}, {0.95f, 0.6f, 0.3f}, {0.8f, 0.8f, 1},
      {0.2f, 0.4f, 0.9f}, {1, 1, 1}, {1, 1, 1}},
     {{0.9f, 0.95f, 1}, {0}, {0.7f, 0.8f, 0.9f}, {0}, {0.6f, 0.9f, 0.8f}}, {{0}}, {{0}}},
    {"eight-white", 8, {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 1},
     {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}, {{0}}, {{0}}, {{0}}},
    {"two-absorbing", 2, {0.5f, 1}, {{0.9f, 0.8f, 0.7f}, {0.6f, 0.7f, 0.9f}}, {{0}}, {{0}, {100, 200, 400}}, {{0}}},
    {"eight-absorbing", 8, {0.3f, 0.5f, 0.2f, 0.6f, 0.4f, 0.7f, 0.5f, 1},
     {{0.9f, 0.8f, 0.7f}, {0.5f, 0.9f, 0.4f}, {1, 1, 1}, {0.95f, 0.6f, 0.3f}, {0.8f, 0.8f, 1},
      {0.2f, 0.4f, 0.9f}, {1, 1, 1}, {1, 1, 1}},
     {{0.9f, 0.95f, 1}, {0}, {0.7f, 0.8f, 0.9f}},
     {{0}, {100, 150, 250}, {0}, {300, 100, 50}, {120, 120, 120}, {0}, {60, 200, 90}, {150, 80, 220}}, {{0}}},
    {"two-glowing", 2, {0.5f, 1}, {{0.9f, 0.8f, 0.7f}, {0.6f, 0.7f, 0.9f}}, {{0}}, {{0}}, {{0.05f, 0.1f, 0.2f}, {0.3f, 0.2f, 0.1f}}},
    {"eight-glowing-absorbing", 8, {0.3f, 0.5f, 0.2f, 0.6f, 0.4f, 0.7f, 0.5f, 1},
     {{0.9f, 0.8f, 0.7f}, {0.5f, 0.9f, 0.4f}, {1, 1, 1}, {0.95f, 0.6f, 0.3f}, {0.8f, 0.8f, 1},
      {0.2f, 0.4f, 0.9f}, {1, 1, 1}, {1, 1, 1}},
     {{0.9f, 0.95f, 1}, {0}, {0.7f, 0.8f, 0.9f}},
     {{0}, {100, 150, 250}, {0}, {300, 100, 50}, {120, 120, 120}, {0}, {60, 200, 90}, {150, 80, 220}},
     {{0}, {0.1f, 0.2f, 0.3f}, {0.2f, 0.1f, 0}, {0}, {0.05f, 0.05f, 0.05f}, {0}, {0.3f, 0.1f, 0.2f}, {0.1f, 0.3f, 0.2f}}},
};

/* What gap k (k >= 1) keeps of light crossing it once, face on. */
static double gap_of(const stack *s, int k, int c) { return k < s->n ? exp(-(double)s->sigma[k][c] * GAP_M) : 1.0; }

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
        double below = gap_of(s, k + 1, c) * gap_of(s, k + 1, c) * R; /* down through the gap and up again */
        R = r + t * t * tint_of(s, k, c) * below / (1 - r * below);
    }
    return R;
}

/* One scattering per layer (nacre off): sum_k T_k alpha_k B_k E_k, E_k = prod (1 - alpha_j) tau_j. */
static double single(const stack *s, int c)
{
    double sum = 0, T = 1, E = 1;
    for (int k = 0; k < s->n; ++k) {
        sum += T * s->glow[k][c] * E; /* the glow: of the light entering gap k, seen above it, not covered */
        if (k > 0) T *= gap_of(s, k, c), E *= gap_of(s, k, c);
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
        for (int c = 0; c < 3 && s; ++c) l->sigma_a[c] = s->sigma[k][c], l->glow[c] = s->glow[k][c];
        l->depth_m = k ? GAP_M : 0;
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

static bool glows(const stack *s)
{
    for (int k = 0; k < s->n; ++k)
        if (s->glow[k][0] > 0 || s->glow[k][1] > 0 || s->glow[k][2] > 0) return true;
    return false;
}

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
            /* The key off once per stack is enough to show the talk's form is kept. A glowing stack
             * has no closed form with the key on (the glow is seen with the bounces' weight): the key
             * off in every mode, on in (a') against the reference. */
            if (glows(s) ? ir : (!ir && mi > 0)) continue;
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

/* Whether a stack has an absorbing gap; those must differ from the same stack without, in both
 * forms, else (a) could not see a shader that ignores sigma_a. */
static bool absorbs(const stack *s)
{
    for (int k = 1; k < s->n; ++k)
        if (s->sigma[k][0] > 0 || s->sigma[k][1] > 0 || s->sigma[k][2] > 0) return true;
    return false;
}

static void test_absorption_distinguishes(void)
{
    int seen = 0;
    for (size_t i = 0; i < COUNT(STACKS); ++i) {
        if (!absorbs(&STACKS[i])) continue;
        seen++;
        stack clear = STACKS[i];
        memset(clear.sigma, 0, sizeof clear.sigma);
        double d_on = 0, d_off = 0;
        for (int c = 0; c < 3; ++c)
            d_on = fmax(d_on, fabs(adding(&STACKS[i], c) - adding(&clear, c))),
            d_off = fmax(d_off, fabs(single(&STACKS[i], c) - single(&clear, c)));
        printf("  %-22s absorption changes adding by %.4f, single by %.4f\n", STACKS[i].name, d_on, d_off);
        CHECK_MSG(d_on > 5 * (REL_TOL + ABS_TOL) && d_off > 5 * (REL_TOL + ABS_TOL),
                  "%s: sigma_a changes the forms by only %g, %g", STACKS[i].name, d_on, d_off);
    }
    CHECK_MSG(seen >= 2, "%d absorbing stacks", seen);
    /* The glow must show in the single sum, else (a) could not see a shader that ignores it. */
    for (size_t i = 0; i < COUNT(STACKS); ++i) {
        if (!glows(&STACKS[i])) continue;
        stack dark = STACKS[i];
        memset(dark.glow, 0, sizeof dark.glow);
        double d = 0;
        for (int c = 0; c < 3; ++c) d = fmax(d, fabs(single(&STACKS[i], c) - single(&dark, c)));
        printf("  %-22s the glow changes single by %.4f\n", STACKS[i].name, d);
        CHECK_MSG(d > 5 * (REL_TOL + ABS_TOL), "%s: the glow changes the single sum by only %g", STACKS[i].name, d);
    }
    /* A known value of the gap: 0.5 mm at 400 per m keeps e^-0.2. */
    CHECK_NEAR(gap_of(&STACKS[COUNT(STACKS) - 4], 1, 2), 0.818730753, 1e-6); /* two-absorbing */
}

/* ---- (a') oblique, GPU against the reference ---------------------------------------------- */

/* With `scatter`, each absorbing gap of s also scatters (sigma_s 20 times its sigma_a, g 0.5),
 * so its glow, absorption and light radius are derived (nacre/optics.h): the same comparison
 * then holds the derivation's wiring, and the image must differ from the absorbing one (by 8
 * times the GPU's largest error against the reference, 5e-4). */
static void test_absorption_oblique(nacre_context *ctx, const nacre_mesh *plane, const stack *s, bool scatter)
{
    nacre_frame_desc f = {.camera = {.yaw_deg = 50, .pitch_deg = 20}, .light_count = 1};
    f.lights[0] = rt_dir_light(30, 25, 1, 1, 1, 1);
    for (int mi = 0; mi < 3; ++mi)
        for (int ir = 0; ir <= 1; ++ir) {
            nacre_material *m = material_of(s->alpha, s->base, s, s->n, ir);
            m->lighting = MODES[mi];
            for (int k = 1; scatter && k < s->n; ++k)
                for (int c = 0; c < 3; ++c) m->layers[k].sigma_s[c] = 20 * s->sigma[k][c], m->layers[k].scatter_g = 0.5f;
            nacre_image plain = {0};
            if (scatter) {
                nacre_material *a = material_of(s->alpha, s->base, s, s->n, ir);
                a->lighting = MODES[mi];
                if (!rt_render(ctx, a, plane, SIZE, SIZE, NACRE_PATH_AUTO, &f, &plain, NULL)) CHECK_MSG(0, "render of %s failed", s->name);
                nacre_material_destroy(a);
            }
            nacre_image gpu, ref;
            if (!render_both(ctx, m, plane, &f, &gpu, &ref)) {
                CHECK_MSG(0, "render of %s failed", s->name);
                nacre_material_destroy(m);
                continue;
            }
            size_t covered = 0, bad = 0;
            double worst = 0;
            for (size_t i = 0; i < (size_t)SIZE * SIZE; ++i) {
                const float *g = gpu.rgba + 4 * i, *r = ref.rgba + 4 * i;
                if (!(g[3] > 0.5f && r[3] > 0.5f)) continue;
                covered++;
                for (int c = 0; c < 3; ++c) {
                    double d = fabs((double)g[c] - r[c]);
                    worst = fmax(worst, d);
                    if (!(d <= REL_TOL * r[c] + ABS_TOL)) bad++;
                }
            }
            printf("(a') %s%s, %s, interreflection %s: gpu against ref, max err %.2e over %zu px\n", s->name,
                   scatter ? " scattering" : "", rt_mode_name(MODES[mi]), ir ? "on" : "off", worst, covered);
            if (scatter) {
                double moved = 0;
                for (size_t i = 0; plain.rgba && i < (size_t)SIZE * SIZE * 4; ++i)
                    if (i % 4 != 3) moved = fmax(moved, fabs((double)gpu.rgba[i] - plain.rgba[i]));
                printf("     the scattering gaps change the absorbing stack's image by up to %.4f\n", moved);
                CHECK_MSG(moved > 0.004, "%s: the derived media change the image by only %g", s->name, moved);
                nacre_image_free(&plain);
            }
            CHECK_MSG(covered > (size_t)SIZE * SIZE / 4 && bad == 0, "%s %s: %zu channels off the reference", s->name,
                      rt_mode_name(MODES[mi]), bad);
            nacre_image_free(&gpu);
            nacre_image_free(&ref);
            nacre_material_destroy(m);
        }
}

/* sigma_a through the file format: "cm" units, so per cm in the file and 100 times that per metre. */
static void test_absorption_file(void)
{
    const char *text = "{\"nacre\": 1, \"units\": \"cm\", \"layers\": [{}, {\"depth\": 0.05, \"sigma_a\": [2, 4, 8]},"
                       " {\"depth\": 0.1, \"sigma_a\": 1.5}]}";
    nacre_material *m = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_material_parse(text, strlen(text), "absorb.json", ".", &m, &err) == NACRE_OK, "%s", err.message);
    if (!m) return;
    CHECK(m->layers[0].sigma_a[0] == 0 && m->layers[1].sigma_a[0] == 200.0f && m->layers[1].sigma_a[2] == 800.0f &&
          m->layers[2].sigma_a[1] == 150.0f);
    char sum[4096];
    nacre_material_summary(m, sum, sizeof sum);
    CHECK_STR_CONTAINS(sum, "  sigma_a [2 4 8] /cm\n");
    CHECK_STR_CONTAINS(sum, "  sigma_a 1.5 /cm\n");
    const char *row0 = strstr(sum, "\n    0 "), *first = strstr(sum, "sigma_a");
    CHECK_MSG(row0 && first && first > strchr(row0 + 1, '\n'), "layer 0 shows its default sigma_a");
    /* Written in the file's units, read back equal (nacre_material_write checks that too). */
    const char *path = nt_write_temp("absorb_out.json", "");
    CHECK_MSG(nacre_material_write(m, path, &err) == NACRE_OK, "%s", err.message);
    FILE *f = fopen(path, "rb");
    char out[4096] = "";
    if (f) out[fread(out, 1, sizeof out - 1, f)] = '\0', fclose(f);
    CHECK_STR_CONTAINS(out, "\"sigma_a\": [2, 4, 8]");
    CHECK_STR_CONTAINS(out, "\"sigma_a\": 1.5");
    /* Out of range through the API, in the stored space: -1 per m, and 1e6 per cm and more. */
    m->layers[1].sigma_a[1] = -1;
    CHECK(nacre_material_validate(m, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "layer 1 sigma_a (sigma_a[1]) is -1 per m");
    m->layers[1].sigma_a[1] = 2e8f;
    CHECK(nacre_material_validate(m, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "per cm)");
    nacre_material_destroy(m);
    const char *bad = "{\"nacre\": 1, \"layers\": [{}, {\"sigma_a\": [1, -2, 3]}]}";
    CHECK(nacre_material_parse(bad, strlen(bad), "bad.json", ".", &m, &err) == NACRE_ERROR_PARSE && !m);
    CHECK_STR_CONTAINS(err.message, "bad.json:1:");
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

/* (b') scattering gaps at the ends of their ranges (nacre/optics.h's limits, on the GPU and the
 * reference): a kilometre of the densest scatterer, a dense absorber that barely scatters, a
 * nanometre gap, white layers: finite, and no more light than falls on them. */
static void test_scattering_extreme(nacre_context *ctx, const nacre_mesh *plane)
{
    static const float cases[][3] = {/* sigma_s, sigma_a per metre, depth m */
                                     {1e9f, 0, 1e3f}, {1e-6f, 1e9f, 1e-3f}, {1e9f, 1e9f, 1e-9f}, {5e3f, 10, 1e-9f}};
    nacre_frame_desc f = {.camera = {.yaw_deg = 40, .pitch_deg = 15}, .light_count = 1};
    f.lights[0] = rt_dir_light(20, 30, 1, 1, 1, 1);
    for (size_t i = 0; i < COUNT(cases); ++i)
        for (int ir = 0; ir <= 1; ++ir) {
            const float alpha[3] = {0.5f, 0.5f, 1}, base[3][3] = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
            nacre_material *m = material_of(alpha, base, NULL, 3, ir);
            for (int k = 1; k < 3; ++k) {
                m->layers[k].depth_m = cases[i][2];
                for (int c = 0; c < 3; ++c) m->layers[k].sigma_s[c] = cases[i][0], m->layers[k].sigma_a[c] = cases[i][1];
                m->layers[k].scatter_g = 0.9f;
            }
            nacre_image gpu, ref;
            if (!render_both(ctx, m, plane, &f, &gpu, &ref)) {
                CHECK_MSG(0, "render of case %zu failed", i);
                nacre_material_destroy(m);
                continue;
            }
            const nacre_image *img[2] = {&gpu, &ref};
            for (int j = 0; j < 2; ++j) {
                check c = compare(img[j], NULL);
                printf("(b') scattering sigma_s %g, sigma_a %g, depth %g m, interreflection %s, %s: %zu px in [%.4f, %.4f]\n",
                       cases[i][0], cases[i][1], cases[i][2], ir ? "on" : "off", j ? "ref" : "gpu", c.covered, c.lo, c.hi);
                CHECK_MSG(c.covered > 0 && c.nonfinite == 0 && c.lo >= 0 && c.hi <= 1 + ABS_TOL,
                          "case %zu %s: %zu non-finite, values in [%g, %g]", i, j ? "ref" : "gpu", c.nonfinite, c.lo, c.hi);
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
    NT_RUN(test_absorption_distinguishes);
    NT_RUN(test_absorption_file);
    nacre_context *ctx = rt_context_create();
    nacre_error err = {0};
    nacre_mesh *plane = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    for (size_t i = 0; i < COUNT(STACKS) && plane; ++i) {
        char name[96];
        snprintf(name, sizeof name, "test_known/%s", STACKS[i].name);
        NT_CASE(name, test_known(ctx, plane, &STACKS[i]));
    }
    for (size_t i = 0; i < COUNT(STACKS) && plane; ++i) {
        if (!absorbs(&STACKS[i]) && !glows(&STACKS[i])) continue;
        char name[96];
        snprintf(name, sizeof name, "test_absorption_oblique/%s", STACKS[i].name);
        NT_CASE(name, test_absorption_oblique(ctx, plane, &STACKS[i], false));
        if (glows(&STACKS[i])) continue; /* a hand-set glow beside sigma_s is refused */
        snprintf(name, sizeof name, "test_scattering_oblique/%s", STACKS[i].name);
        NT_CASE(name, test_absorption_oblique(ctx, plane, &STACKS[i], true));
    }
    if (plane) {
        NT_CASE("test_scattering_extreme", test_scattering_extreme(ctx, plane));
        NT_CASE("test_deep_white/0.5", test_deep_white(ctx, plane, 0.5f));
        NT_CASE("test_deep_white/1", test_deep_white(ctx, plane, 1.0f));
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_interrefl");
}
