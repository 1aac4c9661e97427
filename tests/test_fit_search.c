/* nacre fit's parts on the CPU (tools/fit): the Nelder-Mead search and the fitted parameters.
 *  (a) the search finds the minimum of a shifted, scaled quadratic in 1 to 8 dimensions and of
 *      Rosenbrock's valley in 2, within its evaluation budget; a NAN stops it and is reported;
 *  (b) the parameter vector: 0 is the start exactly; each name moves only its own values; the
 *      tint absorption never raises a tint; the format's ranges clamp; bad lists are refused
 *      with a message naming the entry;
 *  (c) the error less the reference's noise: a reference made as nacre phys makes it (the mean
 *      of two independent noisy halves, its change half their difference) over part of the
 *      frame, against an image of known error: the plain RMSE holds the noise, the cleaned one
 *      gives the known error back. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fit/fit.h"
#include "testlib.h"

typedef struct quad { int n, calls, nan_after; } quad;

static double quadratic(void *user, const double *x)
{
    quad *q = user;
    if (q->nan_after && ++q->calls > q->nan_after) return NAN;
    double s = 1.0;
    for (int i = 0; i < q->n; ++i) s += (i + 1) * (x[i] - 0.3 * (i + 1)) * (x[i] - 0.3 * (i + 1));
    return s;
}

static double rosenbrock(void *user, const double *x)
{
    (void)user;
    return 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]) + (1 - x[0]) * (1 - x[0]);
}

static void test_search(void)
{
    for (int n = 1; n <= FIT_MAX_PARAMS; ++n) {
        quad q = {n, 0, 0};
        double x[FIT_MAX_PARAMS] = {0};
        int evals = 0;
        double f = fit_simplex(quadratic, &q, n, x, 0.5, 4000, 1e-12, &evals);
        double worst = 0;
        for (int i = 0; i < n; ++i) worst = fmax(worst, fabs(x[i] - 0.3 * (i + 1)));
        printf("(a) quadratic in %d: minimum %.9f at %.2e from the truth, %d evaluations\n", n, f, worst, evals);
        CHECK_MSG(fabs(f - 1) < 1e-6 && worst < 1e-3, "n = %d: f %.9g, x off by %.3g", n, f, worst);
    }
    double x[2] = {-1.2, 1};
    int evals = 0;
    double f = fit_simplex(rosenbrock, NULL, 2, x, 0.5, 2000, 1e-14, &evals);
    printf("(a) Rosenbrock: %.3g at (%.5f, %.5f), %d evaluations\n", f, x[0], x[1], evals);
    CHECK_MSG(f < 1e-8 && fabs(x[0] - 1) < 1e-3 && fabs(x[1] - 1) < 1e-3, "Rosenbrock: %.3g at (%g, %g)", f, x[0],
              x[1]);
    /* The budget holds: a search never evaluates more than it may (beyond the step it is in). */
    quad q = {3, 0, 0};
    double y[3] = {0, 0, 0};
    fit_simplex(quadratic, &q, 3, y, 0.5, 10, 0, &evals);
    CHECK_MSG(evals <= 10 + 3, "budget 10: %d evaluations", evals);
    /* A failed evaluation stops the search; x is left as given. */
    quad bad = {2, 0, 5};
    double z[2] = {0.25, 0.5};
    f = fit_simplex(quadratic, &bad, 2, z, 0.5, 100, 0, &evals);
    CHECK_MSG(isnan(f) && evals == 6 && z[0] == 0.25 && z[1] == 0.5, "NAN: f %g after %d, x (%g, %g)", f, evals, z[0],
              z[1]);
}

static nacre_material *stack(void)
{
    nacre_material *m = nacre_material_create_default(3);
    m->blur_per_depth[0] = 2, m->blur_per_depth[1] = 1, m->blur_per_depth[2] = 0.5f;
    for (int k = 1; k < 3; ++k) m->layers[k].depth_m = 1e-3f * k;
    m->layers[0].tint[0] = 0.5f;
    m->layers[1].blur[2] = 3;
    return m;
}

static void test_space(void)
{
    nacre_material *m = stack(), *w = stack();
    fit_space s;
    char msg[256];
    CHECK(fit_space_init(&s, m, "blur_per_depth,view_falloff,blur,tint", msg, sizeof msg) && s.n == 6);
    double x[FIT_MAX_PARAMS] = {0};
    fit_space_apply(&s, x, w);
    /* 0 is the start; a zero view_falloff becomes the total depth it means. */
    CHECK(!memcmp(w->blur_per_depth, m->blur_per_depth, sizeof m->blur_per_depth));
    CHECK_MSG(fabsf(w->view_falloff_m - 3e-3f) < 1e-9f, "view_falloff %g", w->view_falloff_m);
    for (int k = 0; k < 3; ++k) {
        CHECK(!memcmp(w->layers[k].blur, m->layers[k].blur, sizeof m->layers[k].blur));
        CHECK(!memcmp(w->layers[k].tint, m->layers[k].tint, sizeof m->layers[k].tint));
    }
    /* blur_per_depth: one factor keeps the channels' ratio. */
    x[0] = log(3.0);
    fit_space_apply(&s, x, w);
    CHECK_MSG(fabsf(w->blur_per_depth[0] - 6) < 1e-5f && fabsf(w->blur_per_depth[2] - 1.5f) < 1e-5f, "%g %g",
              w->blur_per_depth[0], w->blur_per_depth[2]);
    /* Clamped to the format's range. */
    x[0] = 20, x[2] = 20;
    fit_space_apply(&s, x, w);
    CHECK(w->blur_per_depth[0] == 1000 && w->layers[1].blur[2] == 1000);
    /* The absorption, whatever its sign: never above the start's tint, the deeper gap absorbing
     * more (layer 1's tint covers the 2 mm gap below it, layer 0's the 1 mm one). */
    x[3] = -0.8, x[4] = 0.8, x[5] = 0;
    fit_space_apply(&s, x, w);
    CHECK_MSG(fabsf(w->layers[0].tint[0] - 0.5f * expf(-0.64f / 3)) < 1e-6f, "tint %g", w->layers[0].tint[0]);
    CHECK_MSG(fabsf(w->layers[1].tint[1] - expf(-0.64f * 2 / 3)) < 1e-6f, "tint %g", w->layers[1].tint[1]);
    CHECK(w->layers[1].tint[2] == 1 && w->layers[2].tint[0] == 1);
    char d[256];
    fit_space_describe(&s, w, d, sizeof d);
    printf("(b) %s\n", d);
    CHECK_STR_CONTAINS(d, "blur_per_depth 1000, view_falloff 3 mm, blur 1000 1000");
    /* The per-channel form moves each channel alone. */
    CHECK(fit_space_init(&s, m, "blur_per_depth.rgb", msg, sizeof msg) && s.n == 3);
    double y[FIT_MAX_PARAMS] = {0, log(2.0), 0};
    fit_space_apply(&s, y, w);
    CHECK(w->blur_per_depth[0] == 2 && fabsf(w->blur_per_depth[1] - 2) < 1e-6f && w->blur_per_depth[2] == 0.5f);
    /* The outer tint: layer 0's alone, on top of the spread absorption, never above it. */
    CHECK(fit_space_init(&s, m, "tint,tint.outer", msg, sizeof msg) && s.n == 6);
    double t[FIT_MAX_PARAMS] = {0, 0, 0, 0.5, -1, 0};
    fit_space_apply(&s, t, w);
    CHECK_MSG(fabsf(w->layers[0].tint[0] - 0.5f * expf(-0.25f)) < 1e-6f && fabsf(w->layers[0].tint[1] - expf(-1.0f)) < 1e-6f &&
              w->layers[0].tint[2] == 1, "tint %g %g %g", w->layers[0].tint[0],
              w->layers[0].tint[1], w->layers[0].tint[2]);
    CHECK(w->layers[1].tint[1] == 1 && w->layers[1].tint[2] == 1);
    fit_space_describe(&s, w, d, sizeof d);
    printf("(t) %s\n", d);
    CHECK_STR_CONTAINS(d, "outer tint (linear) [0.3894, 0.3679, 1]");
    /* Refused lists. */
    static const struct { const char *list, *want; } bad[] = {
        {"blur_per_depth,colour", "\"colour\" is not a fitted parameter"},
        {"tint,tint", "\"tint\" is given twice"},
        {"blur_per_depth,blur_per_depth.rgb", "the same parameter"},
        {"", "nothing to fit"},
        {"view_falloff,", "an empty entry"},
        {",tint", "an empty entry"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        bool ok = fit_space_init(&s, m, bad[i].list, msg, sizeof msg);
        CHECK_MSG(!ok && strstr(msg, bad[i].want), "\"%s\": %s", bad[i].list, ok ? "accepted" : msg);
    }
    /* The inner layers, alike: opacity and constant colour in (0, 1), the outer and the deepest
     * untouched; the start as it was at 0. */
    nacre_material *four = nacre_material_create_default(4), *w4 = nacre_material_create_default(4);
    for (int k = 1; k < 4; ++k) four->layers[k].depth_m = 1e-3f;
    four->layers[1].opacity = four->layers[2].opacity = 0;
    CHECK(fit_space_init(&s, four, "inner_opacity,inner_base", msg, sizeof msg) && s.n == 4);
    double z[FIT_MAX_PARAMS] = {0};
    fit_space_apply(&s, z, w4);
    CHECK(w4->layers[1].opacity == 0 && w4->layers[2].base_color[0] == four->layers[2].base_color[0]);
    double big[FIT_MAX_PARAMS] = {40, -40, 0, 3};
    fit_space_apply(&s, big, w4);
    CHECK_MSG(w4->layers[1].opacity > 0.999f && w4->layers[2].opacity == w4->layers[1].opacity && w4->layers[1].opacity <= 1,
              "opacity %g", w4->layers[1].opacity);
    CHECK(w4->layers[0].opacity == four->layers[0].opacity && w4->layers[3].opacity == four->layers[3].opacity);
    CHECK(w4->layers[1].base_color[0] >= 0 && w4->layers[1].base_color[0] < 1e-3f && w4->layers[2].base_color[2] > 0.8f);
    CHECK(w4->layers[3].base_color[0] == four->layers[3].base_color[0]);
    four->layers[2].base_source = NACRE_SOURCE_MAP;
    CHECK(!fit_space_init(&s, four, "inner_base", msg, sizeof msg) && strstr(msg, "layer 2's base is a map"));
    nacre_material_destroy(four);
    nacre_material_destroy(w4);
    nacre_material *two = nacre_material_create_default(2);
    CHECK(!fit_space_init(&s, two, "inner_opacity", msg, sizeof msg) && strstr(msg, "has none"));
    nacre_material_destroy(two);
    nacre_material *one = nacre_material_create_default(1);
    CHECK(!fit_space_init(&s, one, "view_falloff", msg, sizeof msg) && strstr(msg, "one-layer"));
    nacre_material_destroy(one);
    nacre_material_destroy(m);
    nacre_material_destroy(w);
}

/* A standard normal deviate from a fixed linear congruential stream (Box-Muller). */
static double gauss(unsigned *state)
{
    double u[2];
    for (int i = 0; i < 2; ++i) {
        *state = *state * 1664525u + 1013904223u;
        u[i] = ((*state >> 8) + 0.5) / 16777216.0;
    }
    return sqrt(-2 * log(u[0])) * cos(6.283185307179586 * u[1]);
}

static void test_noise(void)
{
    enum { W = 96, H = 64 };
    static float ref_px[4 * W * H], img_px[4 * W * H];
    const double sigma = 0.05, err = 0.02; /* each half's noise; the image's own error */
    unsigned state = 7;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            float *r = ref_px + 4 * (y * W + x), *m = img_px + 4 * (y * W + x);
            bool in_ref = x < 2 * W / 3; /* the reference covers two thirds, the image all */
            for (int c = 0; c < 3; ++c) {
                double truth = 0.3 + 0.2 * sin(0.1 * x + c) * cos(0.07 * y);
                double a = truth + sigma * gauss(&state), b = truth + sigma * gauss(&state);
                r[c] = in_ref ? (float)(0.5 * (a + b)) : 0;
                m[c] = in_ref ? (float)(truth + ((x + y + c) % 2 ? err : -err)) : 0.01f;
            }
            r[3] = in_ref, m[3] = 1;
        }
    /* nacre_phys.py: change = RMS over every pixel's RGB of (more - mean) / 2, mean the first half */
    state = 7;
    double se = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 3; ++c) {
                double truth = 0.3 + 0.2 * sin(0.1 * x + c) * cos(0.07 * y);
                double a = truth + sigma * gauss(&state), b = truth + sigma * gauss(&state);
                if (x < 2 * W / 3) se += 0.25 * (b - a) * (b - a);
            }
    double change = sqrt(se / (3.0 * W * H));
    phys_result ref = {.image = {W, H, ref_px}, .samples = 2, .change = change};
    nacre_image img = {W, H, img_px};
    double share = 0, mse = fit_mse(&img, &ref.image, &share);
    /* outside the reference the image (0.01 there) is compared with 0 */
    double known = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 3; ++c) {
                double truth = 0.3 + 0.2 * sin(0.1 * x + c) * cos(0.07 * y), d = img_px[4 * (y * W + x) + c] -
                                                                                    (x < 2 * W / 3 ? truth : 0);
                known += d * d;
            }
    known /= 3.0 * W * H;
    double clean = mse - share * phys_noise_ms(&ref);
    printf("(c) noise %.5f (halves %.3f): MSE %.6f, less the noise %.6f, known %.6f, share %.3f\n",
           sqrt(phys_noise_ms(&ref)), sigma, mse, clean, known, share);
    CHECK_MSG(fabs(share - 2.0 / 3) < 0.02, "share %.4f, not 2/3", share);
    CHECK_MSG(fabs(sqrt(phys_noise_ms(&ref)) - sigma / sqrt(2)) < 0.002, "noise %.5f against %.5f",
              sqrt(phys_noise_ms(&ref)), sigma / sqrt(2));
    CHECK_MSG(fabs(clean - known) < 0.03 * known, "cleaned MSE %.6g against the known %.6g", clean, known);
    CHECK_MSG(mse - known > 0.1 * known, "the plain MSE %.6g should hold the noise over %.6g", mse, known);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_fit_search");
    NT_RUN(test_search);
    NT_RUN(test_space);
    NT_RUN(test_noise);
    return nt_finish("test_fit_search");
}
