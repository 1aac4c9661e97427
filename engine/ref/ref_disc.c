/* The exact disc mean that replaces every Poisson-disc blur: the midpoint rule on equal-area
 * polar cells (uniform weight over the disc's area, the same centre as the GPU's taps), refined
 * by doubling both the ring and the sector count until no channel moves by more than the
 * tolerance. For a piecewise-smooth integrand the error shrinks about 4x per level, so the last
 * change bounds the remaining error by about a third of the tolerance. */
#include <math.h>
#include <stdlib.h>

#include "error.h"
#include "ref_disc.h"

static const double PI = 3.14159265358979323846;

static size_t level_count(int l) { return (size_t)6 << (2 * l); } /* 2^l rings x 6*2^l sectors */

nacre_result ref_disc_table_init(ref_disc_table *t, nacre_error *err)
{
    size_t total = 0;
    for (int l = 0; l < REF_DISC_LEVELS; ++l) t->first[l] = total, total += level_count(l);
    t->first[REF_DISC_LEVELS] = total;
    t->pts = malloc(sizeof(double) * 2 * total);
    if (!t->pts) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the disc sample table");
    for (int l = 0; l < REF_DISC_LEVELS; ++l) {
        const int rings = 1 << l, sectors = 6 << l;
        double *p = t->pts + 2 * t->first[l];
        for (int i = 0; i < rings; ++i) {
            /* Equal-area rings: radius^2 uniform in [0, 1]. Alternate rings are rotated by half a
             * sector so the sample rows do not line up radially. */
            double r = sqrt((i + 0.5) / rings);
            for (int j = 0; j < sectors; ++j) {
                double a = 2.0 * PI * (j + 0.5 + 0.5 * (i & 1)) / sectors;
                *p++ = r * cos(a);
                *p++ = r * sin(a);
            }
        }
    }
    return NACRE_OK;
}

void ref_disc_table_free(ref_disc_table *t)
{
    free(t->pts);
    t->pts = NULL;
}

static void level_mean(const ref_disc_table *t, int l, ref_disc_fn fn, const void *ctx, int channels, double *out)
{
    double acc[REF_DISC_MAX_CHANNELS] = {0}, v[REF_DISC_MAX_CHANNELS];
    const size_t n = level_count(l);
    const double *p = t->pts + 2 * t->first[l];
    for (size_t i = 0; i < n; ++i) {
        fn(ctx, p[2 * i], p[2 * i + 1], v);
        for (int c = 0; c < channels; ++c) acc[c] += v[c];
    }
    for (int c = 0; c < channels; ++c) out[c] = acc[c] / (double)n;
}

static double change(const double *a, const double *b, int channels, int ratio)
{
    double d = 0;
    for (int c = 0; c < channels; ++c) {
        double x = a[c], y = b[c];
        if (ratio >= 0 && c != ratio) {
            if (a[ratio] > 0 && b[ratio] > 0) x /= a[ratio], y /= b[ratio];
            else if (a[ratio] > 0 || b[ratio] > 0) return INFINITY; /* coverage appeared: refine */
        }
        d = fmax(d, fabs(x - y));
    }
    return d;
}

void ref_disc_mean(const ref_disc_table *t, ref_disc_fn fn, const void *ctx, int channels, int ratio, double extent,
                   double tol, double *out, ref_counters *cnt)
{
    /* Start where samples are about two detail widths apart (the polar cells of level l are
     * about 0.72 / 2^l of the radius wide), then refine. */
    int l = 0;
    while (l < REF_DISC_LEVELS - 2 && (double)(1 << l) < 0.36 * extent) l++;
    double prev[REF_DISC_MAX_CHANNELS];
    level_mean(t, l, fn, ctx, channels, prev);
    cnt->samples += level_count(l);
    cnt->integrals++;
    for (;;) {
        if (l + 1 >= REF_DISC_LEVELS) {
            cnt->unconverged++;
            break;
        }
        double next[REF_DISC_MAX_CHANNELS];
        level_mean(t, ++l, fn, ctx, channels, next);
        cnt->samples += level_count(l);
        double d = change(prev, next, channels, ratio);
        for (int c = 0; c < channels; ++c) prev[c] = next[c];
        if (d <= tol) break;
    }
    for (int c = 0; c < channels; ++c) out[c] = prev[c];
}

/* The point at radius t (t^2 uniform over the disc) goes to radius sqrt(-2 ln(1 - t^2)), the
 * same direction: equal-area cells become equal-mass cells of the Gaussian. */
double ref_gauss_warp(double px, double py)
{
    double t2 = px * px + py * py;
    if (!(t2 > 1e-12)) return sqrt(2.0); /* the limit at the centre */
    return sqrt(-2.0 * log1p(-fmin(t2, 1.0 - 1e-15)) / t2);
}
