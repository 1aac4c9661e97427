/* An environment's specular part, computed once on the CPU when it is loaded (docs/lookdev.md,
 * "Environment specular"): the radiance prefiltered by GGX lobes of rising roughness, one mip
 * level each (the split sum's first factor, with N = V = R as usual), and the table of the
 * second factor, the directional albedo over (N.V, roughness). On the CPU, not in a compute pass:
 * the reference reads the very same numbers, the work is small (about 10^7 lookups, tens of
 * milliseconds once per image), and an environment with no GPU then costs no pipeline at all. */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "nacre/image.h"
#include "shared.h"

#define PI 3.14159265358979323846
/* Importance samples per prefiltered texel and per table texel. */
#define LOBE_SAMPLES 256
#define DFG_SAMPLES 1024

/* An equirectangular rgba image read at (u, v) as a sampler with u repeating and v clamped reads
 * it: texel centres at (i + 0.5) / w, bilinear between the four nearest. */
static void bilinear(const float *rgba, int w, int h, double u, double v, double out[3])
{
    double x = u * w - 0.5, y = v * h - 0.5;
    double fx = floor(x), fy = floor(y), ax = x - fx, ay = y - fy;
    int x0 = (int)fx, y0 = (int)fy;
    out[0] = out[1] = out[2] = 0;
    for (int j = 0; j < 2; ++j) {
        int yy = y0 + j;
        yy = yy < 0 ? 0 : yy >= h ? h - 1 : yy;
        for (int i = 0; i < 2; ++i) {
            int xx = (x0 + i) % w;
            if (xx < 0) xx += w;
            double wt = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
            const float *p = rgba + ((size_t)yy * (size_t)w + (size_t)xx) * 4;
            for (int c = 0; c < 3; ++c) out[c] += wt * p[c];
        }
    }
}

/* A mip chain read at a fractional level, linear between the two around it (clamped). */
static void trilinear(float *const *levels, const int *w, const int *h, int count, double lod, double u, double v,
                      double out[3])
{
    lod = lod < 0 ? 0 : lod > count - 1 ? count - 1 : lod;
    int l0 = (int)floor(lod), l1 = l0 + 1 < count ? l0 + 1 : l0;
    double f = lod - l0, a[3], b[3];
    bilinear(levels[l0], w[l0], h[l0], u, v, a);
    bilinear(levels[l1], w[l1], h[l1], u, v, b);
    for (int c = 0; c < 3; ++c) out[c] = a[c] + f * (b[c] - a[c]);
}

/* The (u, v) of unit direction d in an image turned by rotation_deg: nacre_env_direction inverted. */
static void uv_of(const double d[3], double rotation_deg, double *u, double *v)
{
    double y = d[1] > 1 ? 1 : d[1] < -1 ? -1 : d[1];
    *u = 0.5 - atan2(d[0], d[2]) / (2 * PI) + rotation_deg / 360.0;
    *v = acos(y) / PI;
}

static double radical_inverse(unsigned k)
{
    k = (k << 16) | (k >> 16);
    k = ((k & 0x55555555u) << 1) | ((k & 0xAAAAAAAAu) >> 1);
    k = ((k & 0x33333333u) << 2) | ((k & 0xCCCCCCCCu) >> 2);
    k = ((k & 0x0F0F0F0Fu) << 4) | ((k & 0xF0F0F0F0u) >> 4);
    k = ((k & 0x00FF00FFu) << 8) | ((k & 0xFF00FF00u) >> 8);
    return k * (1.0 / 4294967296.0);
}

/* GGX's half vector for the point (xi1, xi2), in the frame whose z is the normal. */
static void ggx_half(double xi1, double xi2, double a2, double h[3])
{
    double ct = sqrt((1 - xi2) / (1 + (a2 - 1) * xi2)), st = sqrt(fmax(1 - ct * ct, 0)), phi = 2 * PI * xi1;
    h[0] = st * cos(phi), h[1] = st * sin(phi), h[2] = ct;
}

static double ggx_d(double nh, double a2)
{
    double d = nh * nh * (a2 - 1) + 1;
    return a2 / (PI * d * d);
}

/* Two unit vectors completing n to an orthonormal frame. */
static void frame_of(const double n[3], double t[3], double b[3])
{
    double a[3] = {fabs(n[1]) < 0.99 ? 0 : 1, fabs(n[1]) < 0.99 ? 1 : 0, 0};
    t[0] = a[1] * n[2] - a[2] * n[1], t[1] = a[2] * n[0] - a[0] * n[2], t[2] = a[0] * n[1] - a[1] * n[0];
    double l = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    for (int c = 0; c < 3; ++c) t[c] /= l;
    b[0] = n[1] * t[2] - n[2] * t[1], b[1] = n[2] * t[0] - n[0] * t[2], b[2] = n[0] * t[1] - n[1] * t[0];
}

/* The source at NACRE_ENV_WIDTH x /2, each texel the mean of the source texels it covers
 * (bilinear reads on a grid as fine as the source), negatives floored at 0. */
static nacre_result base_level(const nacre_image *env, float *out, int w, int h, nacre_error *err)
{
    for (size_t i = 0; i < (size_t)env->width * (size_t)env->height; ++i)
        for (int c = 0; c < 3; ++c)
            if (!isfinite(env->rgba[i * 4 + (size_t)c]))
                return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "environment: pixel (%d, %d) holds %g, not a radiance",
                                 (int)(i % (size_t)env->width), (int)(i / (size_t)env->width), (double)env->rgba[i * 4 + (size_t)c]);
    int sx = (env->width + w - 1) / w, sy = (env->height + h - 1) / h;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double acc[3] = {0};
            for (int j = 0; j < sy; ++j)
                for (int i = 0; i < sx; ++i) {
                    double p[3];
                    bilinear(env->rgba, env->width, env->height, (x + (i + 0.5) / sx) / w, (y + (j + 0.5) / sy) / h, p);
                    for (int c = 0; c < 3; ++c) acc[c] += p[c] > 0 ? p[c] : 0;
                }
            float *o = out + ((size_t)y * (size_t)w + (size_t)x) * 4;
            for (int c = 0; c < 3; ++c) o[c] = (float)(acc[c] / (sx * sy));
            o[3] = 1;
        }
    return NACRE_OK;
}

/* Level `lv` of the output: the radiance around each texel's direction weighted by the GGX lobe
 * of its roughness, by importance sampling with each sample read from the source's box-filtered
 * chain at the level of the sample's solid angle (Krivanek and Colbert's filtered importance
 * sampling), so a few hundred samples leave no visible noise. */
static void lobe_level(float *const *chain, const int *cw, const int *ch, int chain_levels, int lv, float *out)
{
    int w = NACRE_ENV_WIDTH >> lv, h = (NACRE_ENV_WIDTH / 2) >> lv;
    double r = (double)lv / (NACRE_ENV_LEVELS - 1), alpha = fmax(r * r, NACRE_GGX_ALPHA_MIN), a2 = alpha * alpha;
    double texel_sr = 4 * PI / ((double)cw[0] * ch[0]);
    /* With v = n the samples' light directions, weights and levels are the same in every
     * texel's own frame: made once per level. */
    double ls[LOBE_SAMPLES][3], wt[LOBE_SAMPLES], lod[LOBE_SAMPLES];
    int count = 0;
    for (unsigned k = 0; k < LOBE_SAMPLES; ++k) {
        double hl[3];
        ggx_half((k + 0.5) / LOBE_SAMPLES, radical_inverse(k), a2, hl);
        double nh = hl[2], nl = 2 * nh * nh - 1;
        if (nl <= 0) continue;
        ls[count][0] = 2 * nh * hl[0], ls[count][1] = 2 * nh * hl[1], ls[count][2] = nl;
        wt[count] = nl;
        /* The sample's solid angle 1 / (N pdf), pdf of l = D nh / (4 v.h) = D / 4, in texels of level 0. */
        lod[count] = 0.5 * log2(1.0 / (LOBE_SAMPLES * ggx_d(nh, a2) / 4 * texel_sr)) + 1;
        ++count;
    }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double n[3], t[3], b[3], acc[3] = {0}, wsum = 0;
            nacre_env_direction((x + 0.5) / w, (y + 0.5) / h, 0, n);
            frame_of(n, t, b);
            for (int k = 0; k < count; ++k) {
                double l[3], u, v, p[3];
                for (int c = 0; c < 3; ++c) l[c] = t[c] * ls[k][0] + b[c] * ls[k][1] + n[c] * ls[k][2];
                uv_of(l, 0, &u, &v);
                trilinear(chain, cw, ch, chain_levels, lod[k], u, v, p);
                for (int c = 0; c < 3; ++c) acc[c] += p[c] * wt[k];
                wsum += wt[k];
            }
            float *o = out + ((size_t)y * (size_t)w + (size_t)x) * 4;
            for (int c = 0; c < 3; ++c) o[c] = (float)(wsum > 0 ? acc[c] / wsum : 0);
            o[3] = 1;
        }
}

nacre_result nacre_env_specular_make(const nacre_image *env, nacre_env_specular *out, nacre_error *err)
{
    static atomic_ullong next_id = 1;
    memset(out, 0, sizeof *out);
    if (!env || !env->rgba || env->width < 2 || env->height < 1)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "environment: no image (%dx%d)", env ? env->width : 0,
                         env ? env->height : 0);
    /* The source's chain: level 0 at the output's size, then 2 x 2 means down to 2 x 1. */
    enum { CHAIN = 8 };
    float *chain[CHAIN] = {0};
    int cw[CHAIN], ch[CHAIN], n = 0;
    for (int w = NACRE_ENV_WIDTH; w >= 2 && n < CHAIN; w /= 2, ++n) {
        cw[n] = w, ch[n] = w / 2;
        if (!(chain[n] = malloc((size_t)cw[n] * (size_t)ch[n] * 4 * sizeof(float)))) goto oom;
    }
    nacre_result r = base_level(env, chain[0], cw[0], ch[0], err);
    if (r != NACRE_OK) {
        for (int i = 0; i < n; ++i) free(chain[i]);
        return r;
    }
    for (int l = 1; l < n; ++l)
        for (int y = 0; y < ch[l]; ++y)
            for (int x = 0; x < cw[l]; ++x)
                for (int c = 0; c < 4; ++c) {
                    const float *s = chain[l - 1];
                    size_t w0 = (size_t)cw[l - 1], a = (size_t)(2 * y) * w0 + (size_t)(2 * x);
                    chain[l][((size_t)y * (size_t)cw[l] + (size_t)x) * 4 + (size_t)c] =
                        0.25f * (s[a * 4 + (size_t)c] + s[(a + 1) * 4 + (size_t)c] + s[(a + w0) * 4 + (size_t)c] +
                                 s[(a + w0 + 1) * 4 + (size_t)c]);
                }
    out->width = NACRE_ENV_WIDTH, out->height = NACRE_ENV_WIDTH / 2, out->levels = NACRE_ENV_LEVELS;
    out->rgba[0] = chain[0];
    chain[0] = NULL;
    for (int lv = 1; lv < NACRE_ENV_LEVELS; ++lv) {
        size_t texels = (size_t)(NACRE_ENV_WIDTH >> lv) * (size_t)((NACRE_ENV_WIDTH / 2) >> lv);
        if (!(out->rgba[lv] = malloc(texels * 4 * sizeof(float)))) goto oom;
        /* Read from the unfiltered chain, whose level 0 out->rgba[0] now holds. */
        float *src[CHAIN];
        for (int i = 0; i < n; ++i) src[i] = i ? chain[i] : out->rgba[0];
        lobe_level(src, cw, ch, n, lv, out->rgba[lv]);
    }
    for (int i = 0; i < n; ++i) free(chain[i]);
    out->id = atomic_fetch_add(&next_id, 1);
    return NACRE_OK;
oom:
    for (int i = 0; i < n; ++i) free(chain[i]);
    nacre_env_specular_free(out);
    return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "environment: out of memory for its prefiltered radiance");
}

void nacre_env_specular_free(nacre_env_specular *s)
{
    if (!s) return;
    for (int i = 0; i < NACRE_ENV_LEVELS; ++i) free(s->rgba[i]);
    memset(s, 0, sizeof *s);
}

void nacre_env_specular_read(const nacre_env_specular *s, const double d[3], double rotation_deg, double lod,
                             double out[3])
{
    int w[NACRE_ENV_LEVELS], h[NACRE_ENV_LEVELS];
    for (int i = 0; i < s->levels; ++i) w[i] = s->width >> i, h[i] = s->height >> i;
    double u, v;
    uv_of(d, rotation_deg, &u, &v);
    trilinear((float *const *)s->rgba, w, h, s->levels, lod, u, v, out);
}

void nacre_env_dfg_table(float *rgba)
{
    const int N = NACRE_ENV_DFG;
    for (int j = 0; j < N; ++j) {
        double r = (j + 0.5) / N, alpha = fmax(r * r, NACRE_GGX_ALPHA_MIN), a2 = alpha * alpha;
        double power = 2 / a2 - 2;
        for (int i = 0; i < N; ++i) {
            double nv = (i + 0.5) / N, v[3] = {sqrt(1 - nv * nv), 0, nv};
            double A = 0, B = 0, C = 0;
            for (unsigned k = 0; k < DFG_SAMPLES; ++k) {
                double xi1 = (k + 0.5) / DFG_SAMPLES, xi2 = radical_inverse(k), h[3];
                /* GGX: f cos / pdf = 4 Vis nl vh / nh, split by Schlick's Fresnel into F0's scale and bias. */
                ggx_half(xi1, xi2, a2, h);
                double vh = v[0] * h[0] + v[2] * h[2], nl = 2 * vh * h[2] - v[2];
                if (nl > 0 && vh > 0) {
                    double vis = 0.5 / fmax(nl * sqrt(nv * nv * (1 - a2) + a2) + nv * sqrt(nl * nl * (1 - a2) + a2), 1e-7);
                    double g = 4 * vis * nl * vh / h[2], fc = pow(1 - vh, 5);
                    A += (1 - fc) * g, B += fc * g;
                }
                /* Blinn-Phong's (N.H)^power: h drawn by (power + 1) / (2 pi) cos^power, so
                 * (power + 1) / (8 pi) of the lobe's integral of N.L is the mean of v.h N.L. */
                double ct = pow(xi2, 1 / (power + 1)), st = sqrt(fmax(1 - ct * ct, 0)), phi = 2 * PI * xi1;
                double hb[3] = {st * cos(phi), st * sin(phi), ct};
                double vhb = v[0] * hb[0] + v[2] * hb[2], nlb = 2 * vhb * hb[2] - v[2];
                if (nlb > 0 && vhb > 0) C += vhb * nlb;
            }
            float *o = rgba + ((size_t)j * (size_t)N + (size_t)i) * 4;
            o[0] = (float)(A / DFG_SAMPLES), o[1] = (float)(B / DFG_SAMPLES), o[2] = (float)(C / DFG_SAMPLES), o[3] = 1;
        }
    }
}

void nacre_env_dfg_read(const float *table, double nv, double roughness, double out[3])
{
    const int N = NACRE_ENV_DFG;
    double x = nv * N - 0.5, y = roughness * N - 0.5;
    double fx = floor(x), fy = floor(y), ax = x - fx, ay = y - fy;
    out[0] = out[1] = out[2] = 0;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            int xx = (int)fx + i, yy = (int)fy + j;
            xx = xx < 0 ? 0 : xx >= N ? N - 1 : xx;
            yy = yy < 0 ? 0 : yy >= N ? N - 1 : yy;
            double wt = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
            for (int c = 0; c < 3; ++c) out[c] += wt * table[((size_t)yy * (size_t)N + (size_t)xx) * 4 + (size_t)c];
        }
}

void nacre_env_read(const nacre_image *env, const double d[3], double rotation_deg, double out[3])
{
    double u, v;
    uv_of(d, rotation_deg, &u, &v);
    bilinear(env->rgba, env->width, env->height, u, v, out);
}
