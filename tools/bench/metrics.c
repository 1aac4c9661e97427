/* Error metrics against the reference: RMSE and largest error in linear light, PSNR, SSIM on
 * luminance (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, K1 0.01, K2 0.03), each
 * channel's least-squares gain and the RMSE after it, and on the tone-mapped display image its
 * sRGB PSNR and mean CIEDE2000 (bench.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "nacre/image.h"
#include "nacre/util.h"

enum { WIN = 11, HALF = WIN / 2 };

/* Clamped to [0,1] (NaN -> 0) before the curve: SSIM is taken on displayable values. */
static double srgb_encode(double x)
{
    if (!(x > 0)) return 0;
    if (x >= 1) return 1;
    return nacre_srgb_encode(x);
}

/* Gaussian-weighted means of the five SSIM moments by separable filtering of the valid
 * region (windows entirely inside the image). */
double bench_ssim_luma(const float *a, const float *b, const unsigned char *mask, int w, int h)
{
    if (w < WIN || h < WIN) return NAN;
    double g[WIN], gs = 0;
    for (int i = 0; i < WIN; ++i) gs += g[i] = exp(-(double)((i - HALF) * (i - HALF)) / (2 * 1.5 * 1.5));
    for (int i = 0; i < WIN; ++i) g[i] /= gs;
    int vw = w - WIN + 1, vh = h - WIN + 1;
    size_t n = (size_t)vw * h;
    double *rows = malloc(sizeof(double) * 5 * n);
    if (!rows) return NAN;
    /* Horizontal pass: 5 moments (a, b, a^2, b^2, ab) for every row, valid columns only. */
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < vw; ++x) {
            double m[5] = {0};
            for (int i = 0; i < WIN; ++i) {
                double pa = a[(size_t)y * w + x + i], pb = b[(size_t)y * w + x + i];
                m[0] += g[i] * pa, m[1] += g[i] * pb, m[2] += g[i] * pa * pa, m[3] += g[i] * pb * pb,
                    m[4] += g[i] * pa * pb;
            }
            for (int k = 0; k < 5; ++k) rows[(size_t)k * n + (size_t)y * vw + x] = m[k];
        }
    const double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
    double sum = 0;
    long count = 0;
    for (int y = 0; y < vh; ++y)
        for (int x = 0; x < vw; ++x) {
            if (mask && !mask[(size_t)(y + HALF) * w + x + HALF]) continue;
            double m[5] = {0};
            for (int i = 0; i < WIN; ++i)
                for (int k = 0; k < 5; ++k) m[k] += g[i] * rows[(size_t)k * n + (size_t)(y + i) * vw + x];
            double va = m[2] - m[0] * m[0], vb = m[3] - m[1] * m[1], cov = m[4] - m[0] * m[1];
            sum += ((2 * m[0] * m[1] + C1) * (2 * cov + C2)) / ((m[0] * m[0] + m[1] * m[1] + C1) * (va + vb + C2));
            count++;
        }
    free(rows);
    return count ? sum / (double)count : NAN;
}

/* The display image's colour of a linear pixel: finite, tone-mapped as nacre render's default. */
static void display(const float *p, double out[3])
{
    float rgb[3];
    for (int c = 0; c < 3; ++c) rgb[c] = isfinite(p[c]) ? p[c] : 0;
    nacre_tonemap_rgb(NACRE_TONEMAP_NEUTRAL, rgb);
    for (int c = 0; c < 3; ++c) out[c] = rgb[c];
}

/* Gains, the RMSE after them, the display PSNR and CIEDE2000 over the masked pixels. */
static void level_and_display(const nacre_image *test, const nacre_image *ref, const unsigned char *mask, size_t n,
                              long covered, bench_error *out)
{
    double pq[3] = {0}, pp[3] = {0}, qq[3] = {0}, se = 0, de = 0;
    for (size_t i = 0; i < n; ++i) {
        if (!mask[i]) continue;
        const float *p = test->rgba + 4 * i, *q = ref->rgba + 4 * i;
        double dp[3], dq[3], lp[3], lq[3];
        for (int c = 0; c < 3; ++c) {
            double a = isfinite(p[c]) ? p[c] : 0, b = isfinite(q[c]) ? q[c] : 0;
            pq[c] += a * b, pp[c] += a * a, qq[c] += b * b;
        }
        display(p, dp), display(q, dq);
        for (int c = 0; c < 3; ++c) {
            double d = srgb_encode(dp[c]) - srgb_encode(dq[c]);
            se += d * d;
        }
        bench_linear_srgb_to_lab(dp, lp), bench_linear_srgb_to_lab(dq, lq);
        de += bench_ciede2000(lp, lq);
    }
    double left = 0;
    for (int c = 0; c < 3; ++c) {
        out->gain[c] = pp[c] > 0 ? pq[c] / pp[c] : 1.0;
        /* sum (g p - q)^2 = g^2 pp - 2 g pq + qq */
        left += fmax(out->gain[c] * out->gain[c] * pp[c] - 2 * out->gain[c] * pq[c] + qq[c], 0.0);
    }
    out->rmse_gain = sqrt(left / (3.0 * (double)covered));
    double rmse_srgb = sqrt(se / (3.0 * (double)covered));
    out->psnr_srgb_db = rmse_srgb > 1e-10 ? 20 * log10(1 / rmse_srgb) : 200;
    out->de2000 = de / (double)covered;
}

bool bench_compare(const nacre_image *test, const nacre_image *ref, bench_error *out)
{
    memset(out, 0, sizeof *out);
    out->rmse = out->psnr_db = out->ssim = out->max_abs = NAN;
    out->gain[0] = out->gain[1] = out->gain[2] = out->rmse_gain = out->psnr_srgb_db = out->de2000 = NAN;
    if (!test->rgba || !ref->rgba || test->width != ref->width || test->height != ref->height) return false;
    int w = ref->width, h = ref->height;
    size_t n = (size_t)w * h;
    float *la = malloc(sizeof(float) * n), *lb = malloc(sizeof(float) * n);
    unsigned char *mask = malloc(n);
    if (!la || !lb || !mask) {
        free(la), free(lb), free(mask);
        return false;
    }
    double se = 0, max_abs = 0;
    long covered = 0;
    for (size_t i = 0; i < n; ++i) {
        const float *p = test->rgba + 4 * i, *q = ref->rgba + 4 * i;
        /* Non-finite values count as the largest possible error rather than vanishing. */
        mask[i] = p[3] > 0 || q[3] > 0;
        double ya = 0, yb = 0;
        static const double Y[3] = {0.2126, 0.7152, 0.0722};
        for (int c = 0; c < 3; ++c) {
            double d = isfinite(p[c]) && isfinite(q[c]) ? (double)p[c] - q[c] : 1e3;
            if (mask[i]) {
                se += d * d;
                if (fabs(d) > max_abs) max_abs = fabs(d);
            }
            ya += Y[c] * (isfinite(p[c]) ? p[c] : 0), yb += Y[c] * (isfinite(q[c]) ? q[c] : 0);
        }
        covered += mask[i];
        la[i] = (float)srgb_encode(ya), lb[i] = (float)srgb_encode(yb);
    }
    if (covered > 0) {
        out->rmse = sqrt(se / (3.0 * (double)covered));
        out->max_abs = max_abs;
        out->psnr_db = out->rmse > 1e-10 ? 20 * log10(1 / out->rmse) : 200;
        out->ssim = bench_ssim_luma(la, lb, mask, w, h);
        level_and_display(test, ref, mask, n, covered, out);
    }
    out->covered = covered;
    free(la), free(lb), free(mask);
    return covered > 0;
}
