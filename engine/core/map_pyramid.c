/* Gaussian pyramids on the CPU (map_pyramid.h). Each level is made from the one above by a
 * separable Gaussian of the variance the two levels differ by, evaluated at the new level's
 * texel centres, so the levels' variances are exact rather than those of a 2x2 box. */
#include "map_pyramid.h"

#include <math.h>
#include <stdlib.h>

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

/* One axis: n_out samples from n_in along a line of `stride` floats, a Gaussian of sigma
 * (input texels) at each output texel's centre, wrapped. */
static void filter_line(const float *in, int n_in, size_t in_stride, float *out, int n_out, size_t out_stride,
                        int channels, double sigma)
{
    const double scale = (double)n_in / n_out;
    const int reach = (int)ceil(4.0 * sigma) + 1;
    for (int o = 0; o < n_out; ++o) {
        double c = (o + 0.5) * scale - 0.5, acc[4] = {0, 0, 0, 0}, wsum = 0;
        int j0 = (int)floor(c) - reach, j1 = (int)ceil(c) + reach;
        for (int j = j0; j <= j1; ++j) {
            double d = (j - c) / sigma, w = exp(-0.5 * d * d);
            int jj = ((j % n_in) + n_in) % n_in;
            const float *p = in + (size_t)jj * in_stride;
            for (int ch = 0; ch < channels; ++ch) acc[ch] += w * p[ch];
            wsum += w;
        }
        float *q = out + (size_t)o * out_stride;
        for (int ch = 0; ch < channels; ++ch) q[ch] = (float)(acc[ch] / wsum);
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
        double sx = step_sigma(l, (double)w / pw), sy = step_sigma(l, (double)h / ph);
        const size_t C = (size_t)channels;
        for (int y = 0; y < ph; ++y)
            filter_line(cur + (size_t)y * pw * C, pw, C, tmp + (size_t)y * nw * C, nw, C, channels, sx);
        for (int x = 0; x < nw; ++x)
            filter_line(tmp + (size_t)x * C, ph, (size_t)nw * C, next + (size_t)x * C, nh, (size_t)nw * C, channels, sy);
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
