/* The reference renderer (nacre/ref.h) on the CPU alone, against known answers to 1e-6:
 *  (a) one constant layer on the plane under directional lights (one behind it) is
 *      base * (ambient + sum I max(N.L, 0)) at every covered pixel, in all three modes;
 *  (b) clear layers at depth 0 over an opaque, textured layer give the layer alone, with the
 *      outer specular on, in all three modes;
 *  (c) the pieces: the footprint box mean against brute-force integration of the bilinear
 *      texture (inside, across the wrap, wider than the summed-area threshold), the disc mean
 *      on polynomials with known means;
 *  (d) the image is bit-identical on 1, 2 and 3 threads (light maps with gutters and with a
 *      stretch map included); progress reaches 1 and can cancel; bad arguments are refused. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/ref.h"
#include "ref_disc.h"
#include "ref_tex.h"
#include "testlib.h"

#define KNOWN_TOL 1e-6

static const nacre_lighting MODES[3] = {NACRE_LIGHTING_LIGHTMAP, NACRE_LIGHTING_NORMAL_TAPS,
                                        NACRE_LIGHTING_BLURRED_NORMAL};

static nacre_light dir_light(float yaw, float pitch, float intensity, float r, float g, float b)
{
    nacre_light l = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {r, g, b}, .intensity = intensity};
    nacre_light_direction(yaw, pitch, l.direction);
    return l;
}

static bool render(const nacre_material *m, const nacre_mesh *mesh, int size, const nacre_frame_desc *f, int threads,
                   nacre_image *out, nacre_ref_stats *st)
{
    nacre_error err = {0};
    nacre_ref_desc d = {.material = m, .mesh = mesh, .width = size, .height = size, .frame = *f, .threads = threads,
                        .lightmap_size = 256, .stats = st};
    nacre_result r = nacre_ref_render(&d, out, &err);
    if (r != NACRE_OK) fprintf(stderr, "nacre_ref_render: %s: %s\n", nacre_result_name(r), err.message);
    return r == NACRE_OK;
}

/* ---- (a) ---------------------------------------------------------------------------------- */

/* The closed form of tests/test_render_known.c's constant layer, written out again on purpose:
 * each known-answer test holds its expectation beside the renderer it checks, so that a change
 * to one of them cannot move the other's answer with it. */
static void test_constant_layer(const nacre_mesh *plane)
{
    nacre_material *m = nacre_material_create_default(1);
    const float base[3] = {0.6f, 0.3f, 0.15f}, amb[3] = {0.05f, 0.04f, 0.03f};
    memcpy(m->layers[0].base_color, base, sizeof base);
    memcpy(m->ambient, amb, sizeof amb);
    m->specular_strength = 0;
    nacre_frame_desc f = {.camera = {.yaw_deg = 10, .pitch_deg = -5}, .light_count = 2};
    f.lights[0] = dir_light(30, 40, 1.5f, 1.0f, 0.8f, 0.6f);
    f.lights[1] = dir_light(180, 10, 2.0f, 1, 1, 1); /* behind the plane: max(N.L, 0) drops it */
    double expect[3];
    for (int c = 0; c < 3; ++c) {
        double E = amb[c];
        for (int i = 0; i < f.light_count; ++i) {
            const nacre_light *l = &f.lights[i];
            double len = sqrt((double)l->direction[0] * l->direction[0] + (double)l->direction[1] * l->direction[1] +
                              (double)l->direction[2] * l->direction[2]);
            E += (double)l->intensity * l->color[c] * fmax(l->direction[2] / len, 0.0); /* N = +Z */
        }
        expect[c] = base[c] * E;
    }
    for (int mi = 0; mi < 3; ++mi) {
        m->lighting = MODES[mi];
        nacre_image img;
        if (!render(m, plane, 64, &f, 2, &img, NULL)) {
            CHECK(0);
            continue;
        }
        size_t covered = 0, bad = 0;
        double worst = 0;
        for (size_t i = 0; i < (size_t)img.width * img.height; ++i) {
            const float *p = img.rgba + 4 * i;
            if (p[3] == 0) {
                CHECK(p[0] == 0 && p[1] == 0 && p[2] == 0);
                continue;
            }
            CHECK(p[3] == 1);
            covered++;
            for (int c = 0; c < 3; ++c) {
                double d = fabs(p[c] - expect[c]);
                if (!(d <= KNOWN_TOL)) bad++;
                if (!(d <= worst)) worst = d;
            }
        }
        printf("(a) %-14s covered %zu of %d px, max abs err %.2e\n", nacre_lighting_name(MODES[mi]), covered,
               img.width * img.height, worst);
        CHECK_MSG(covered > (size_t)(img.width * img.height) / 3, "plane covers only %zu px", covered);
        CHECK_MSG(bad == 0, "%s: %zu channels off by more than %g (worst %.3g)", nacre_lighting_name(MODES[mi]), bad,
                  KNOWN_TOL, worst);
        nacre_image_free(&img);
    }
    nacre_material_destroy(m);
}

/* ---- (b) ---------------------------------------------------------------------------------- */

static void stripes(nacre_image *t)
{
    for (int y = 0; y < t->height; ++y)
        for (int x = 0; x < t->width; ++x) {
            float *p = t->rgba + 4 * ((size_t)y * t->width + x);
            p[0] = (float)(0.5 + 0.4 * sin(0.4 * x + 0.1 * y));
            p[1] = (float)(0.5 + 0.4 * cos(0.3 * y));
            p[2] = (float)((x / 4 + y / 4) % 2 ? 0.8 : 0.2);
            p[3] = 1;
        }
}

static void test_clear_layers(const nacre_mesh *plane, const char *tex_path)
{
    nacre_material *alone = nacre_material_create_default(1), *stack = nacre_material_create_default(4);
    alone->layers[0].base_source = NACRE_SOURCE_MAP;
    alone->layers[0].base_path = strdup(tex_path);
    for (int k = 0; k < 3; ++k) {
        nacre_layer *l = &stack->layers[k];
        l->opacity = 0;
        l->base_color[0] = 1, l->base_color[1] = 0, l->base_color[2] = 1; /* must never show */
        l->tint[0] = 1, l->tint[1] = 1, l->tint[2] = 1;
    }
    stack->layers[3].base_source = NACRE_SOURCE_MAP;
    stack->layers[3].base_path = strdup(tex_path);
    nacre_material *ms[2] = {alone, stack};
    for (int i = 0; i < 2; ++i) {
        ms[i]->specular_strength = 0.5f;
        ms[i]->ambient[0] = 0.05f, ms[i]->ambient[1] = 0.06f, ms[i]->ambient[2] = 0.07f;
    }
    nacre_frame_desc f = {.camera = {.yaw_deg = 20, .pitch_deg = 25}, .light_count = 1};
    f.lights[0] = dir_light(-30, 50, 1.2f, 1, 0.9f, 0.8f);
    for (int mi = 0; mi < 3; ++mi) {
        nacre_image img[2];
        bool ok = true;
        for (int i = 0; i < 2; ++i) {
            ms[i]->lighting = MODES[mi];
            ok = render(ms[i], plane, 48, &f, 2, &img[i], NULL) && ok;
        }
        CHECK(ok);
        if (!ok) continue;
        nacre_image_diff d;
        CHECK(nacre_image_compare(&img[1], &img[0], &d, NULL) == NACRE_OK);
        size_t covered = 0;
        for (size_t i = 0; i < (size_t)img[0].width * img[0].height; ++i) covered += img[0].rgba[4 * i + 3] > 0;
        printf("(b) %-14s 3 clear layers + opaque vs opaque alone: max abs %.2e (covered %zu)\n",
               nacre_lighting_name(MODES[mi]), d.max_abs, covered);
        CHECK_MSG(d.max_abs <= KNOWN_TOL, "%s: max abs %.3g > %g", nacre_lighting_name(MODES[mi]), d.max_abs, KNOWN_TOL);
        CHECK(covered > 500);
        CHECK(d.mean_a[0] > 0.01); /* lit, not black */
        nacre_image_free(&img[0]);
        nacre_image_free(&img[1]);
    }
    nacre_material_destroy(alone);
    nacre_material_destroy(stack);
}

/* ---- (c) ---------------------------------------------------------------------------------- */

/* Breakpoints of [a, b] (texel units) at texel centres, where the bilinear pieces meet. */
static int pieces(double a, double b, double *cuts)
{
    int n = 0;
    cuts[n++] = a;
    for (double c = floor(a - 0.5) + 1.5; c < b; c += 1.0)
        if (c > a) cuts[n++] = c;
    cuts[n++] = b;
    return n;
}

/* The box mean the slow way: between texel centres the reconstruction is bilinear, which the
 * midpoint rule integrates exactly, so summing piece by piece is exact up to rounding. */
static void brute_box(const ref_tex *t, double u, double v, double side, double *out)
{
    static double xs[512], ys[512];
    double x = u * t->w, y = v * t->h, acc[4] = {0, 0, 0, 0};
    int nx = pieces(x - side / 2, x + side / 2, xs), ny = pieces(y - side / 2, y + side / 2, ys);
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            double s[4], area = (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]);
            ref_tex_bilinear(t, 0, 0.5 * (xs[i] + xs[i + 1]) / t->w, 0.5 * (ys[j] + ys[j + 1]) / t->h, s);
            for (int c = 0; c < t->channels; ++c) acc[c] += s[c] * area;
        }
    for (int c = 0; c < t->channels; ++c) out[c] = acc[c] / (side * side);
}

static void test_box(const char *tex_path)
{
    nacre_material *m = nacre_material_create_default(1);
    m->layers[0].base_source = NACRE_SOURCE_MAP;
    m->layers[0].base_path = strdup(tex_path);
    ref_tex t;
    int idx[NACRE_MAX_LAYERS], surface = 0;
    nacre_error err = {0};
    CHECK(ref_tex_load(&t, REF_KIND_BASE, m, idx, &surface, &err) == NACRE_OK);
    CHECK(idx[0] == 0 && surface == -1 && t.channels == 4);
    /* Inside, across the wrap at u = 0 and v = 1, sub-texel, direct sums, summed-area table,
     * and a box wider than the whole map. */
    const double cases[][3] = {{0.37, 0.61, 0.5}, {0.01, 0.98, 3.3}, {0.5, 0.5, 7.9}, {0.2, 0.7, 8.1},
                               {0.003, 0.4, 23.7}, {0.8, 0.995, 41.0}, {0.3, 0.3, 90.0}};
    double worst = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        double a[4], b[4];
        ref_tex_box(&t, 0, cases[i][0], cases[i][1], cases[i][2], a);
        brute_box(&t, cases[i][0], cases[i][1], cases[i][2], b);
        for (int c = 0; c < 4; ++c) worst = fmax(worst, fabs(a[c] - b[c]));
    }
    printf("(c) box mean vs piecewise-exact integration: max diff %.2e\n", worst);
    CHECK_MSG(worst < 1e-10, "box mean off by %.3g", worst);
    /* Zero width is the bilinear value. */
    double a[4], b[4];
    ref_tex_box(&t, 0, 0.123, 0.456, 0, a);
    ref_tex_bilinear(&t, 0, 0.123, 0.456, b);
    CHECK(a[0] == b[0] && a[3] == b[3]);
    ref_tex_free(&t);
    nacre_material_destroy(m);
}

/* Mean over the unit disc of |x - a|: with x = sin t, (2/pi) * integral of |sin t - a| cos^2 t
 * over [-pi/2, pi/2], split at the kink and done by Simpson's rule on smooth pieces. */
static double kink_mean(double a)
{
    const double PI = 3.14159265358979323846, k = asin(a);
    const double lo[2] = {-PI / 2, k}, hi[2] = {k, PI / 2};
    double sum = 0;
    for (int p = 0; p < 2; ++p) {
        const int n = 20000;
        double h = (hi[p] - lo[p]) / n;
        for (int i = 0; i <= n; ++i) {
            double t = lo[p] + i * h, f = fabs(sin(t) - a) * cos(t) * cos(t);
            sum += f * h / 3 * (i == 0 || i == n ? 1 : i % 2 ? 4 : 2);
        }
    }
    return 2.0 / PI * sum;
}

static void poly_fn(const void *ctx, double x, double y, double *out)
{
    (void)ctx;
    out[0] = x * x;             /* mean 1/4 */
    out[1] = 2 + x - 3 * y;     /* mean 2 */
    out[2] = x * x * y * y;     /* mean 1/24 */
    out[3] = x * x * x * x;     /* mean 1/8 */
    out[4] = fabs(x - 0.3);     /* a kink, like bilinear texels: kink_mean(0.3) */
}

static void test_disc(void)
{
    ref_disc_table t;
    nacre_error err = {0};
    CHECK(ref_disc_table_init(&t, &err) == NACRE_OK);
    const double expect[5] = {0.25, 2.0, 1.0 / 24.0, 1.0 / 8.0, kink_mean(0.3)};
    const double tols[4] = {1e-2, 1e-3, 1e-4, 1e-5};
    for (int i = 0; i < 4; ++i) {
        ref_counters c = {0};
        double out[5];
        ref_disc_mean(&t, poly_fn, NULL, 5, -1, 1.0, tols[i], out, &c);
        double worst = 0;
        for (int k = 0; k < 5; ++k) worst = fmax(worst, fabs(out[k] - expect[k]));
        printf("(c) disc mean at tolerance %g: max error %.2e with %llu samples\n", tols[i], worst,
               (unsigned long long)c.samples);
        CHECK_MSG(worst <= tols[i], "disc mean off by %.3g at tolerance %g", worst, tols[i]);
        CHECK(c.unconverged == 0 && c.integrals == 1);
    }
    ref_disc_table_free(&t);
}

/* ---- (d) ---------------------------------------------------------------------------------- */

typedef struct progress_log {
    int calls;
    double last;
    bool monotonic, cancel;
} progress_log;

static bool on_progress(void *user, double f)
{
    progress_log *p = user;
    if (f < p->last) p->monotonic = false;
    p->last = f;
    p->calls++;
    return !p->cancel;
}

static void test_threads_and_api(const nacre_mesh *plane, const char *tex_path)
{
    nacre_material *m = nacre_material_create_default(3);
    m->layers[0].base_source = NACRE_SOURCE_MAP;
    m->layers[0].base_path = strdup(tex_path);
    m->layers[0].opacity_source = NACRE_SOURCE_BASE_ALPHA;
    m->layers[0].opacity = 0.4f;
    m->layers[1].depth_m = 0.002f, m->layers[1].opacity = 0.3f;
    m->layers[2].depth_m = 0.003f;
    m->layers[2].base_source = NACRE_SOURCE_MAP;
    m->layers[2].base_path = strdup(tex_path);
    m->specular_strength = 0.3f;
    nacre_frame_desc f = {.camera = {.yaw_deg = 25, .pitch_deg = 20}};
    for (int mi = 0; mi < 3; ++mi) {
        m->lighting = MODES[mi];
        nacre_image one, two;
        nacre_ref_stats s1, s2;
        bool ok = render(m, plane, 24, &f, 1, &one, &s1) && render(m, plane, 24, &f, 2, &two, &s2);
        CHECK(ok);
        if (!ok) continue;
        CHECK_MSG(memcmp(one.rgba, two.rgba, sizeof(float) * 4 * 24 * 24) == 0, "%s: 1 and 2 threads differ",
                  nacre_lighting_name(MODES[mi]));
        CHECK(s1.disc_integrals == s2.disc_integrals && s1.disc_samples == s2.disc_samples);
        CHECK(s1.disc_integrals > 0 && s1.unconverged == 0);
        CHECK(s2.threads == 2 && (MODES[mi] == NACRE_LIGHTING_LIGHTMAP) == (s2.lightmap_size == 256));
        printf("(d) %-14s 1 vs 2 threads identical; %llu disc means, %llu samples\n", nacre_lighting_name(MODES[mi]),
               (unsigned long long)s1.disc_integrals, (unsigned long long)s1.disc_samples);
        nacre_image_free(&one);
        nacre_image_free(&two);
    }

    /* Light maps on meshes with UV gutters (cube: dilation) and varying density (heart: the
     * stretch map): finite, covered, and the same on 1 and 3 threads. */
    const char *meshes[2] = {"cube", "heart"};
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    for (int i = 0; i < 2; ++i) {
        nacre_mesh *mesh = NULL;
        nacre_error merr = {0};
        CHECK(nacre_mesh_create_builtin(meshes[i], &mesh, &merr) == NACRE_OK);
        if (!mesh) continue;
        nacre_image one, three;
        bool ok = render(m, mesh, 20, &f, 1, &one, NULL) && render(m, mesh, 20, &f, 3, &three, NULL);
        CHECK(ok);
        if (ok) {
            size_t covered = 0, bad = 0;
            for (size_t p = 0; p < 20 * 20; ++p) {
                covered += one.rgba[4 * p + 3] > 0;
                for (int c = 0; c < 4; ++c) bad += !isfinite(one.rgba[4 * p + c]);
            }
            CHECK_MSG(memcmp(one.rgba, three.rgba, sizeof(float) * 4 * 20 * 20) == 0, "%s: 1 and 3 threads differ",
                      meshes[i]);
            CHECK_MSG(covered > 40 && bad == 0, "%s: %zu covered, %zu non-finite", meshes[i], covered, bad);
            printf("(d) lightmap on the %s: %zu px covered, 1 vs 3 threads identical\n", meshes[i], covered);
            nacre_image_free(&one);
            nacre_image_free(&three);
        }
        nacre_mesh_destroy(mesh);
    }

    nacre_error err = {0};
    nacre_image img;
    progress_log log = {.monotonic = true};
    nacre_ref_desc d = {.material = m, .mesh = plane, .width = 16, .height = 16, .frame = f, .lightmap_size = 128,
                        .progress = on_progress, .progress_user = &log};
    CHECK(nacre_ref_render(&d, &img, &err) == NACRE_OK);
    CHECK(log.calls >= 1 && log.last == 1.0 && log.monotonic);
    nacre_image_free(&img);
    log = (progress_log){.monotonic = true, .cancel = true};
    CHECK(nacre_ref_render(&d, &img, &err) != NACRE_OK);
    CHECK_STR_CONTAINS(err.message, "cancelled");
    CHECK(img.rgba == NULL);

    nacre_ref_desc bad = d;
    bad.progress = NULL;
    bad.material = NULL;
    CHECK(nacre_ref_render(&bad, &img, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    bad = d, bad.progress = NULL, bad.tolerance = -1;
    CHECK(nacre_ref_render(&bad, &img, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    bad = d, bad.progress = NULL, bad.lightmap_size = 8;
    CHECK(nacre_ref_render(&bad, &img, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    bad = d, bad.progress = NULL, bad.threads = -2;
    CHECK(nacre_ref_render(&bad, &img, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_ref_known");
    nacre_error err = {0};
    nacre_mesh *plane = NULL;
    if (nacre_mesh_create_builtin("plane", &plane, &err) != NACRE_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    nacre_image tex = {64, 32, calloc(64 * 32 * 4, sizeof(float))};
    stripes(&tex);
    const char *tex_path = nt_write_temp("ref_known_stripes.png", "");
    CHECK(tex.rgba && nacre_image_write(tex_path, &tex, &err) == NACRE_OK);
    free(tex.rgba);

    NT_RUN_WITH(test_constant_layer, plane);
    NT_RUN_WITH(test_clear_layers, plane, tex_path);
    NT_RUN_WITH(test_box, tex_path);
    NT_RUN(test_disc);
    NT_RUN_WITH(test_threads_and_api, plane, tex_path);
    nacre_mesh_destroy(plane);
    return nt_finish("test_ref_known");
}
