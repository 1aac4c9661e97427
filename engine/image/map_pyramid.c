/* Gaussian pyramids on the CPU (map_pyramid.h). Each level is made from the one above by a
 * separable Gaussian of the variance the two levels differ by, evaluated at the new level's
 * texel centres, so the levels' variances are exact rather than those of a 2x2 box. */
#include "map_pyramid.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/util.h"
#include "shared.h"

static int level_side(int s, int level)
{
    int v = s >> level;
    return v > 0 ? v : 1;
}

size_t nacre_map_pyramid_bytes(int w, int h, int channels, int levels)
{
    size_t n = 0;
    for (int l = 1; l < levels; ++l) n += (size_t)level_side(w, l) * (size_t)level_side(h, l) * (size_t)channels;
    return n;
}

/* One axis' weights: for each of n_out samples from n_in, a Gaussian of sigma (input texels) at
 * the output texel's centre, normalized, over the `taps` input texels from first[o] (wrapped).
 * Computed once per level and axis, so a row costs multiply-adds only. */
typedef struct axis_weights {
    int taps, *index; /* n_out x taps input texels, wrapped */
    float *w;         /* n_out x taps */
} axis_weights;

static bool axis_weights_make(axis_weights *a, int n_in, int n_out, double sigma)
{
    const double scale = (double)n_in / n_out;
    const int reach = (int)ceil(4.0 * sigma) + 1;
    a->taps = 2 * reach + 2;
    size_t n = (size_t)n_out * (size_t)a->taps;
    a->index = malloc(sizeof(int) * n);
    a->w = malloc(sizeof(float) * n);
    if (!a->index || !a->w) return false;
    for (int o = 0; o < n_out; ++o) {
        double c = (o + 0.5) * scale - 0.5, sum = 0;
        int j0 = (int)floor(c) - reach;
        float *w = a->w + (size_t)o * a->taps;
        int *ix = a->index + (size_t)o * a->taps;
        for (int t = 0; t < a->taps; ++t) {
            double d = (j0 + t - c) / sigma;
            sum += w[t] = (float)exp(-0.5 * d * d);
            ix[t] = (((j0 + t) % n_in) + n_in) % n_in;
        }
        for (int t = 0; t < a->taps; ++t) w[t] = (float)(w[t] / sum);
    }
    return true;
}

static void axis_weights_free(axis_weights *a)
{
    free(a->index);
    free(a->w);
}

/* Along rows: each of the `rows` rows of n_in texels to n_out. */
static void filter_rows(const axis_weights *a, const float *in, int n_in, float *out, int n_out, int rows, int channels)
{
    const size_t C = (size_t)channels;
    for (int y = 0; y < rows; ++y) {
        const float *r = in + (size_t)y * n_in * C;
        float *q = out + (size_t)y * n_out * C;
        for (int o = 0; o < n_out; ++o) {
            const float *w = a->w + (size_t)o * a->taps;
            const int *ix = a->index + (size_t)o * a->taps;
            float acc[4] = {0, 0, 0, 0};
            for (int t = 0; t < a->taps; ++t)
                for (size_t ch = 0; ch < C; ++ch) acc[ch] += w[t] * r[(size_t)ix[t] * C + ch];
            for (size_t ch = 0; ch < C; ++ch) q[o * C + ch] = acc[ch];
        }
    }
}

/* Along columns, a row at a time (rows are contiguous): out row o is the weighted sum of the
 * input rows its weights name. */
static void filter_columns(const axis_weights *a, const float *in, int n_in, float *out, int n_out, int width,
                           int channels)
{
    const size_t row = (size_t)width * channels;
    (void)n_in;
    for (int o = 0; o < n_out; ++o) {
        float *q = out + (size_t)o * row;
        memset(q, 0, sizeof(float) * row);
        const float *w = a->w + (size_t)o * a->taps;
        const int *ix = a->index + (size_t)o * a->taps;
        for (int t = 0; t < a->taps; ++t) {
            const float *r = in + (size_t)ix[t] * row;
            for (size_t i = 0; i < row; ++i) q[i] += w[t] * r[i];
        }
    }
}

/* The extra sigma, in texels of the level above (spacing `above` level-0 texels), that takes
 * the prefilter from level-1's variance to level's. */
static double step_sigma(int level, double above)
{
    double p_new = NACRE_PYR_PREFILTER * ldexp(1.0, 2 * level);
    double p_old = level > 1 ? NACRE_PYR_PREFILTER * ldexp(1.0, 2 * (level - 1)) : 0.0;
    return sqrt((p_new - p_old) / (above * above));
}

static uint8_t quantize(float v, bool srgb)
{
    double e = srgb ? nacre_srgb_encode(v) : v;
    e = e < 0 ? 0 : e > 1 ? 1 : e;
    return (uint8_t)lrint(e * 255.0);
}

bool nacre_map_pyramid_build(const uint8_t *level0, int w, int h, int channels, bool srgb, int levels, uint8_t *out)
{
    float lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = (float)(srgb ? nacre_srgb_decode(i / 255.0) : i / 255.0);
    float *cur = malloc(sizeof(float) * (size_t)w * h * channels);
    float *tmp = malloc(sizeof(float) * (size_t)level_side(w, 1) * h * channels);
    float *next = malloc(sizeof(float) * (size_t)level_side(w, 1) * level_side(h, 1) * channels);
    bool ok = cur && tmp && next;
    for (size_t t = 0; ok && t < (size_t)w * h; ++t)
        for (int ch = 0; ch < channels; ++ch) {
            uint8_t b = level0[t * channels + ch];
            cur[t * channels + ch] = srgb && ch < 3 ? lut[b] : b / 255.0f;
        }
    int pw = w, ph = h;
    for (int l = 1; ok && l < levels; ++l) {
        int nw = level_side(w, l), nh = level_side(h, l);
        /* Spacing of the level above in level-0 texels: 2^(l-1) for a power-of-two side. */
        axis_weights ax = {0}, ay = {0};
        ok = axis_weights_make(&ax, pw, nw, step_sigma(l, (double)w / pw)) &&
             axis_weights_make(&ay, ph, nh, step_sigma(l, (double)h / ph));
        const size_t C = (size_t)channels;
        if (ok) filter_rows(&ax, cur, pw, tmp, nw, ph, channels);
        if (ok) filter_columns(&ay, tmp, ph, next, nh, nw, channels);
        axis_weights_free(&ax);
        axis_weights_free(&ay);
        if (!ok) break;
        for (size_t t = 0; t < (size_t)nw * nh; ++t)
            for (int ch = 0; ch < channels; ++ch) *out++ = quantize(next[t * C + ch], srgb && ch < 3);
        float *swap = cur;
        cur = next, next = swap; /* the old level's buffer is at least as large as the next one */
        pw = nw, ph = nh;
    }
    free(cur);
    free(tmp);
    free(next);
    return ok;
}
