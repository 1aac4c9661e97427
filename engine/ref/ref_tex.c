/* Material maps for the reference: loaded exactly as engine/gpu/texture.c loads them (per kind,
 * every file resized to the largest of the kind), decoded to linear doubles, and read either
 * bilinearly or as the exact mean of the bilinear reconstruction over a square footprint. The
 * mean replaces the GPU's mip lookups: a mip at lod lambda stands for the texture averaged over
 * 2^lambda texels, and the summed-area table gives that average exactly, at any size. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "io.h"
#include "nacre/util.h"
#include "params.h"
#include "ref_tex.h"

#define MAX_TEXTURE_SIDE 4096 /* texture.c's cap */
/* Footprints narrower than this many texels are summed texel by texel (at most 6x6 reads);
 * wider ones use the summed-area table (9 reads per corner). */
#define BOX_DIRECT_MAX 2.5

static const char *kind_path(const nacre_layer *l, ref_kind kind)
{
    switch (kind) {
    case REF_KIND_BASE: return l->base_source == NACRE_SOURCE_MAP ? l->base_path : NULL;
    case REF_KIND_OPACITY: return l->opacity_source == NACRE_SOURCE_MAP ? l->opacity_path : NULL;
    default: return l->normal_path;
    }
}

static void build_sat(ref_tex *t)
{
    const int w = t->w, h = t->h, c = t->channels;
    const size_t row = (size_t)(w + 1) * c, plane = row * (size_t)(h + 1);
    for (int l = 0; l < t->layers; ++l) {
        double *s = t->sat + plane * l;
        const double *tx = t->texels + (size_t)w * h * c * l;
        memset(s, 0, row * sizeof *s);
        for (int y = 0; y < h; ++y) {
            double *dst = s + row * (y + 1), *above = s + row * y;
            double acc[4] = {0, 0, 0, 0};
            for (int i = 0; i < c; ++i) dst[i] = 0;
            for (int x = 0; x < w; ++x)
                for (int i = 0; i < c; ++i) {
                    acc[i] += tx[((size_t)y * w + x) * c + i];
                    dst[(size_t)(x + 1) * c + i] = above[(size_t)(x + 1) * c + i] + acc[i];
                }
        }
    }
}

nacre_result ref_tex_load(ref_tex *t, ref_kind kind, const nacre_material *m, int index[NACRE_MAX_LAYERS],
                          int *surface_index, nacre_error *err)
{
    memset(t, 0, sizeof *t);
    const char *paths[NACRE_MAX_LAYERS + 1];
    int count = 0;
    /* Every layer's map of the kind, then the outer surface's (texture.c's plan, in its order). */
    for (int k = 0; k <= m->layer_count; ++k) {
        const bool surface = k == m->layer_count;
        const char *p = surface ? nacre_params_surface_map(m, (int)kind) : kind_path(&m->layers[k], kind);
        int *at = surface ? surface_index : &index[k];
        *at = -1;
        if (!p) continue;
        for (int i = 0; i < count && *at < 0; ++i)
            if (strcmp(paths[i], p) == 0) *at = i;
        if (*at < 0) paths[count] = p, *at = count++;
    }
    if (count == 0) return NACRE_OK;
    int w = 1, h = 1;
    for (int i = 0; i < count; ++i) {
        int iw, ih, ic;
        char msg[512];
        if (nacre_io_image_info(paths[i], &iw, &ih, &ic, msg, sizeof msg) != 0)
            return NACRE_ERR(err, NACRE_ERROR_IO, "cannot read texture \"%s\": %s", paths[i], msg);
        if (iw > w) w = iw;
        if (ih > h) h = ih;
    }
    if (w > MAX_TEXTURE_SIDE) w = MAX_TEXTURE_SIDE;
    if (h > MAX_TEXTURE_SIDE) h = MAX_TEXTURE_SIDE;
    t->w = w, t->h = h, t->layers = count;
    t->channels = kind == REF_KIND_BASE ? 4 : kind == REF_KIND_OPACITY ? 1 : 3;
    const size_t n = (size_t)w * h, c = (size_t)t->channels;
    t->texels = malloc(sizeof(double) * n * c * count);
    t->sat = malloc(sizeof(double) * (size_t)(w + 1) * (h + 1) * c * count);
    if (!t->texels || !t->sat) {
        ref_tex_free(t);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for %d textures of %dx%d", count, w, h);
    }
    double lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = kind == REF_KIND_BASE ? nacre_srgb_decode(i / 255.0) : i / 255.0;
    for (int i = 0; i < count; ++i) {
        uint8_t *px = NULL;
        int ow, oh;
        char msg[512];
        if (nacre_io_image_load_rgba8(paths[i], w, h, &px, &ow, &oh, msg, sizeof msg) != 0 || ow != w || oh != h) {
            free(px);
            ref_tex_free(t);
            return NACRE_ERR(err, NACRE_ERROR_IO, "cannot read texture \"%s\": %s", paths[i], msg);
        }
        double *dst = t->texels + n * c * i;
        for (size_t p = 0; p < n; ++p) {
            const uint8_t *s = px + 4 * p;
            if (kind == REF_KIND_BASE) {
                /* An sRGB view decodes colour; alpha stays linear. */
                for (int ch = 0; ch < 3; ++ch) dst[4 * p + ch] = lut[s[ch]];
                dst[4 * p + 3] = s[3] / 255.0;
            } else if (kind == REF_KIND_OPACITY) {
                dst[p] = s[0] / 255.0; /* R8: the red channel, as texture.c keeps it */
            } else {
                for (int ch = 0; ch < 3; ++ch) dst[3 * p + ch] = s[ch] / 255.0;
            }
        }
        free(px);
    }
    build_sat(t);
    return NACRE_OK;
}

void ref_tex_free(ref_tex *t)
{
    free(t->texels);
    free(t->sat);
    memset(t, 0, sizeof *t);
}

static int wrap(int i, int n)
{
    if (i >= 0 && i < n) return i; /* the common case, without a division */
    int r = i % n;
    return r < 0 ? r + n : r;
}

static unsigned wrap_u(uint32_t mode) { return mode >> NACRE_SAMPLER_WRAP_U_SHIFT & 3u; }
static unsigned wrap_v(uint32_t mode) { return mode >> NACRE_SAMPLER_WRAP_V_SHIFT & 3u; }

/* Texel i of an axis of n under a wrap mode (nacre_wrap): the texels extended past the edges. */
static int wrap_index(int i, int n, unsigned m)
{
    if (m == NACRE_WRAP_CLAMP) return i < 0 ? 0 : i >= n ? n - 1 : i;
    if (m == NACRE_WRAP_MIRROR) {
        int r = wrap(i, 2 * n);
        return r < n ? r : 2 * n - 1 - r;
    }
    return wrap(i, n);
}

static const double *texel(const ref_tex *t, int layer, uint32_t mode, int x, int y)
{
    const size_t xi = (size_t)wrap_index(x, t->w, wrap_u(mode)), yi = (size_t)wrap_index(y, t->h, wrap_v(mode));
    return t->texels + (((size_t)layer * t->h + yi) * t->w + xi) * t->channels;
}

/* A coordinate in texels moved by whole periods of its axis (two with mirror) into the first,
 * or with clamp to within `reach` texels past the edges, beyond which the extension is constant
 * along the axis: the same reads either way. */
static double reduce(double x, int n, unsigned m, double reach)
{
    if (m == NACRE_WRAP_CLAMP) return fmin(fmax(x, -reach), n + reach);
    const double p = m == NACRE_WRAP_MIRROR ? 2.0 * n : n;
    return x - floor(x / p) * p;
}

/* floor() for coordinates already known to be finite and moderate. */
static int ifloor(double x)
{
    int i = (int)x;
    return x < i ? i - 1 : i;
}

static void bilinear_mode(const ref_tex *t, int layer, uint32_t mode, double u, double v, double *out)
{
    const int c = t->channels, w = t->w, h = t->h;
    double x = u * w - 0.5, y = v * h - 0.5;
    if (!(fabs(x) < 1e9 && fabs(y) < 1e9) || mode != 0) {
        /* Far away (long parallax), or past an edge that is not repeated: into one period
         * first; NaN reads as 0. */
        x = reduce(x, w, wrap_u(mode), 1.0);
        y = reduce(y, h, wrap_v(mode), 1.0);
        if (!isfinite(x) || !isfinite(y)) {
            for (int i = 0; i < c; ++i) out[i] = 0;
            return;
        }
    }
    int fx = ifloor(x), fy = ifloor(y);
    double ax = x - fx, ay = y - fy;
    const double *p00 = texel(t, layer, mode, fx, fy), *p10 = texel(t, layer, mode, fx + 1, fy);
    const double *p01 = texel(t, layer, mode, fx, fy + 1), *p11 = texel(t, layer, mode, fx + 1, fy + 1);
    for (int i = 0; i < c; ++i)
        out[i] = (1 - ay) * ((1 - ax) * p00[i] + ax * p10[i]) + ay * ((1 - ax) * p01[i] + ax * p11[i]);
}

void ref_tex_bilinear(const ref_tex *t, int layer, double u, double v, double *out)
{
    bilinear_mode(t, layer, 0, u, v, out);
}

/* Integral of the unit tent (support [-1, 1]) from -inf to s. */
static double tent_cdf(double s)
{
    if (s <= -1) return 0;
    if (s < 0) return 0.5 * (s + 1) * (s + 1);
    if (s < 1) return 1 - 0.5 * (1 - s) * (1 - s);
    return 1;
}

/* The signed sum of texels [0, i) along an axis of n under wrap mode m (negative i counts
 * backwards with a minus sign) as terms c * S(idx) of one period's prefix sums S (0 <= idx <=
 * n): repeat q S(n) + S(r); mirror (period 2n, the second half reversed) 2q S(n) + S(r), or
 * (2q + 2) S(n) - S(2n - r) past the fold; clamp the edge texels' S(1) - S(0) and S(n) - S(n-1)
 * once per texel past each edge. Returns the term count. */
static int axis_terms(double i, int n, unsigned m, double c[2], int idx[2])
{
    if (m == NACRE_WRAP_CLAMP) {
        if (i < 0) return c[0] = i, idx[0] = 1, 1;
        if (i <= n) return c[0] = 1, idx[0] = (int)i, 1;
        return c[0] = 1 + (i - n), idx[0] = n, c[1] = -(i - n), idx[1] = n - 1, 2;
    }
    const double p = m == NACRE_WRAP_MIRROR ? 2.0 * n : n, q = floor(i / p);
    const int r = (int)(i - q * p);
    if (m != NACRE_WRAP_MIRROR) return c[0] = q, idx[0] = n, c[1] = 1, idx[1] = r, 2;
    if (r <= n) return c[0] = 2 * q, idx[0] = n, c[1] = 1, idx[1] = r, 2;
    return c[0] = 2 * q + 2, idx[0] = n, c[1] = -1, idx[1] = 2 * n - r, 2;
}

/* Signed prefix sum over texels [0, i) x [0, j) of one layer on the extended plane, from the
 * summed-area table: the product of the two axes' terms. */
static void prefix(const ref_tex *t, int layer, uint32_t mode, double i, double j, double *out)
{
    const int c = t->channels, w = t->w, h = t->h;
    double cx[2], cy[2];
    int ix[2], iy[2];
    const int nx = axis_terms(i, w, wrap_u(mode), cx, ix), ny = axis_terms(j, h, wrap_v(mode), cy, iy);
    const size_t row = (size_t)(w + 1) * c;
    const double *s = t->sat + row * (size_t)(h + 1) * layer;
    for (int k = 0; k < c; ++k) out[k] = 0;
    for (int b = 0; b < ny; ++b)
        for (int a = 0; a < nx; ++a) {
            const double *p = s + row * (size_t)iy[b] + (size_t)ix[a] * c, g = cx[a] * cy[b];
            for (int k = 0; k < c; ++k) out[k] += g * p[k];
        }
}

/* F(x, y): integral of the bilinear reconstruction over [0, x] x [0, y] (texel units, signed,
 * on the extended plane). Texels left of kx (below ky) count fully; kx and kx+1 partially. */
static void corner(const ref_tex *t, int layer, uint32_t mode, double x, double y, double *out)
{
    const int c = t->channels, w = t->w, h = t->h;
    const double kx = floor(x - 0.5), ky = floor(y - 0.5);
    const double gx[2] = {tent_cdf(x - (kx + 0.5)), tent_cdf(x - (kx + 1.5))};
    const double gy[2] = {tent_cdf(y - (ky + 0.5)), tent_cdf(y - (ky + 1.5))};
    double p00[4], px1[4], px2[4], py1[4], py2[4];
    if (kx >= 0 && ky >= 0 && kx + 2 <= w && ky + 2 <= h) {
        /* Inside one period: plain table reads. */
        const size_t row = (size_t)(w + 1) * c;
        const double *s = t->sat + row * (size_t)(h + 1) * layer + row * (size_t)ky + (size_t)kx * c;
        for (int k = 0; k < c; ++k)
            p00[k] = s[k], px1[k] = s[c + k], px2[k] = s[2 * c + k], py1[k] = s[row + k], py2[k] = s[2 * row + k];
    } else {
        prefix(t, layer, mode, kx, ky, p00);
        prefix(t, layer, mode, kx + 1, ky, px1);
        prefix(t, layer, mode, kx + 2, ky, px2);
        prefix(t, layer, mode, kx, ky + 1, py1);
        prefix(t, layer, mode, kx, ky + 2, py2);
    }
    for (int k = 0; k < c; ++k)
        out[k] = p00[k] + gx[0] * (px1[k] - p00[k]) + gx[1] * (px2[k] - px1[k]) + gy[0] * (py1[k] - p00[k]) +
                 gy[1] * (py2[k] - py1[k]);
    for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
            const double *p = texel(t, layer, mode, (int)kx + a, (int)ky + b);
            const double g = gx[a] * gy[b];
            for (int k = 0; k < c; ++k) out[k] += g * p[k];
        }
}

/* Weights of texels i0.. for the mean over [a, b] of the 1-D tent reconstruction; returns the
 * count (at most BOX_DIRECT_MAX + 4). */
static int axis_weights(double a, double b, int *i0, double *w)
{
    const int lo = (int)floor(a - 1.5) + 1, hi = (int)ceil(b + 0.5) - 1;
    const double inv = 1.0 / (b - a);
    int n = 0;
    for (int i = lo; i <= hi; ++i) w[n++] = (tent_cdf(b - (i + 0.5)) - tent_cdf(a - (i + 0.5))) * inv;
    *i0 = lo;
    return n;
}

void ref_tex_box(const ref_tex *t, int layer, double u, double v, double side, double *out)
{
    ref_tex_box_mode(t, layer, 0, u, v, side, out);
}

void ref_tex_box_mode(const ref_tex *t, int layer, uint32_t mode, double u, double v, double side, double *out)
{
    const int c = t->channels;
    if ((mode & NACRE_SAMPLER_NEAREST) && !(side > 1.0)) {
        /* sampler_uv's texel centre read bilinearly: the texel itself. */
        const double x = u * t->w, y = v * t->h;
        if (!(fabs(x) < 1e9 && fabs(y) < 1e9)) {
            for (int k = 0; k < c; ++k) out[k] = 0;
            return;
        }
        const double *p = texel(t, layer, mode, ifloor(reduce(x, t->w, wrap_u(mode), 1.0)),
                                ifloor(reduce(y, t->h, wrap_v(mode), 1.0)));
        for (int k = 0; k < c; ++k) out[k] = p[k];
        return;
    }
    if (!(side > 1e-4)) {
        /* Below 1e-4 texels the box mean equals the point value to ~1e-8 of the texel contrast. */
        bilinear_mode(t, layer, mode, u, v, out);
        return;
    }
    if (side > 1e6) side = 1e6; /* beyond this every texel weighs the same: the whole-map mean */
    const double hs = 0.5 * side;
    /* Keep the centre within one period so the prefix sums stay small and exact. */
    double x = reduce(u * t->w, t->w, wrap_u(mode), hs + 1), y = reduce(v * t->h, t->h, wrap_v(mode), hs + 1);
    if (!isfinite(x) || !isfinite(y)) {
        for (int k = 0; k < c; ++k) out[k] = 0;
        return;
    }
    if (side <= BOX_DIRECT_MAX) {
        double wx[16], wy[16];
        int x0, y0;
        int nx = axis_weights(x - hs, x + hs, &x0, wx), ny = axis_weights(y - hs, y + hs, &y0, wy);
        for (int k = 0; k < c; ++k) out[k] = 0;
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const double *p = texel(t, layer, mode, x0 + i, y0 + j), g = wx[i] * wy[j];
                for (int k = 0; k < c; ++k) out[k] += g * p[k];
            }
        return;
    }
    double f11[4], f01[4], f10[4], f00[4];
    corner(t, layer, mode, x + hs, y + hs, f11);
    corner(t, layer, mode, x - hs, y + hs, f01);
    corner(t, layer, mode, x + hs, y - hs, f10);
    corner(t, layer, mode, x - hs, y - hs, f00);
    const double inv = 1.0 / (side * side);
    for (int k = 0; k < c; ++k) out[k] = (f11[k] - f01[k] - f10[k] + f00[k]) * inv;
}
