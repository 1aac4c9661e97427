/* gen_textures.c - the procedural textures of the sample materials (materials/textures/).
 *
 *   nacre_gentex DIR [NAME...]   write the PNGs (all, or the named ones) into DIR
 *   nacre_gentex --check DIR     regenerate in memory, compare byte for byte with DIR's PNGs
 *   nacre_gentex --list          print the textures this program makes
 *
 * The committed PNGs must be exactly what this program writes, so everything here is
 * deterministic: integer hashing instead of rand(), only floor/sqrt/fabs from libm (exact in
 * IEEE arithmetic, unlike sin/exp/pow whose last bits differ between libm versions), no FMA
 * contraction (built with -ffp-contract=off), and zlib's compress2 at a fixed level.
 *
 * Every texture tiles: all noise is periodic over the unit square, because the renderer samples
 * with REPEAT addressing and parallax offsets wrap across the edges.
 *
 * Conventions the material format expects: base maps are sRGB colour (mixing below is done in
 * sRGB, which is how an artist would paint them), alpha or grey opacity maps are linear, normal
 * maps are tangent space RGB = n*0.5+0.5 with +Z up, red along +u and green towards the top row
 * of the image (-v, as v = 0 is the first row): the OpenGL/glTF convention the engine's tangent
 * frames follow (engine/src/mesh.c).
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <zlib.h>

/* ------------------------------------------------------------------------------------------ */
/* Small maths. Colours are sRGB triples in 0..1.                                              */

typedef struct rgb {
    double r, g, b;
} rgb;

static double clamp01(double x) { return x < 0.0 ? 0.0 : x > 1.0 ? 1.0 : x; }
static double fract(double x) { return x - floor(x); }
static double mixd(double a, double b, double t) { return a + (b - a) * t; }
static double smoothstep(double e0, double e1, double x)
{
    double t = clamp01((x - e0) / (e1 - e0));
    return t * t * (3.0 - 2.0 * t);
}
static double maxd(double a, double b) { return a > b ? a : b; }
static rgb mixc(rgb a, rgb b, double t)
{
    return (rgb){mixd(a.r, b.r, t), mixd(a.g, b.g, t), mixd(a.b, b.b, t)};
}
static rgb scalec(rgb a, double s) { return (rgb){a.r * s, a.g * s, a.b * s}; }

/* A sine-shaped wave of period 1 in [-1, 1] (two parabolas, C1), without libm's sin. */
static double wave(double t)
{
    double s = fract(t);
    return s < 0.5 ? 16.0 * s * (0.5 - s) : -16.0 * (s - 0.5) * (1.0 - s);
}

/* ------------------------------------------------------------------------------------------ */
/* Periodic noise. Lattice coordinates wrap with the given periods, so a pattern sampled at     */
/* (u * px, v * py) for integer px, py repeats exactly over the unit square.                   */

static uint32_t hash3(int32_t x, int32_t y, uint32_t seed)
{
    uint32_t h = (uint32_t)x * 0x8da6b343u ^ (uint32_t)y * 0xd8163841u ^ seed * 0xcb1ab31fu;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

/* Uniform in [0, 1) from a hash and a small salt picking an independent value. */
static double hash01(uint32_t h, uint32_t salt)
{
    uint32_t v = hash3((int32_t)h, (int32_t)salt, 0x5bd1e995u);
    return (double)(v >> 8) * (1.0 / 16777216.0);
}

static int32_t wrapi(int32_t i, int32_t p)
{
    int32_t r = i % p;
    return r < 0 ? r + p : r;
}

static double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

/* 16 unit gradient directions (k * 22.5 degrees). */
static const double grad16[16][2] = {
    {1.0, 0.0}, {0.9238795325, 0.3826834324}, {0.7071067812, 0.7071067812},
    {0.3826834324, 0.9238795325}, {0.0, 1.0}, {-0.3826834324, 0.9238795325},
    {-0.7071067812, 0.7071067812}, {-0.9238795325, 0.3826834324}, {-1.0, 0.0},
    {-0.9238795325, -0.3826834324}, {-0.7071067812, -0.7071067812},
    {-0.3826834324, -0.9238795325}, {0.0, -1.0}, {0.3826834324, -0.9238795325},
    {0.7071067812, -0.7071067812}, {0.9238795325, -0.3826834324},
};

/* Gradient noise, roughly [-1, 1], period px by py lattice cells. */
static double gnoise(double x, double y, int px, int py, uint32_t seed)
{
    double fx = floor(x), fy = floor(y);
    int32_t ix = (int32_t)fx, iy = (int32_t)fy;
    double tx = x - fx, ty = y - fy;
    double d[2][2];
    for (int j = 0; j < 2; j++) {
        for (int i = 0; i < 2; i++) {
            uint32_t h = hash3(wrapi(ix + i, px), wrapi(iy + j, py), seed);
            const double *g = grad16[h >> 28];
            d[j][i] = g[0] * (tx - i) + g[1] * (ty - j);
        }
    }
    double sx = fade(tx), sy = fade(ty);
    double a = mixd(d[0][0], d[0][1], sx), b = mixd(d[1][0], d[1][1], sx);
    return 1.5 * mixd(a, b, sy);
}

/* Value noise in [0, 1], period px by py. */
static double vnoise(double x, double y, int px, int py, uint32_t seed)
{
    double fx = floor(x), fy = floor(y);
    int32_t ix = (int32_t)fx, iy = (int32_t)fy;
    double sx = fade(x - fx), sy = fade(y - fy);
    double c[2][2];
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++)
            c[j][i] = hash01(hash3(wrapi(ix + i, px), wrapi(iy + j, py), seed), 1);
    return mixd(mixd(c[0][0], c[0][1], sx), mixd(c[1][0], c[1][1], sx), sy);
}

/* Fractal sum of gradient noise over the unit square: the first octave has `period` cells per
 * side, each further one twice as many. Roughly [-1, 1]. */
static double fbm_xy(double u, double v, int pu, int pv, int octaves, double gain, uint32_t seed)
{
    double sum = 0.0, amp = 1.0, norm = 0.0;
    for (int o = 0; o < octaves; o++) {
        sum += amp * gnoise(u * pu, v * pv, pu, pv, seed + (uint32_t)o * 1013u);
        norm += amp;
        amp *= gain;
        pu *= 2;
        pv *= 2;
    }
    return sum / norm;
}

static double fbm(double u, double v, int period, int octaves, double gain, uint32_t seed)
{
    return fbm_xy(u, v, period, period, octaves, gain, seed);
}

/* Distance to the zero set of fbm_xy(), to first order (|n| / |grad n|), in units of v when one
 * unit of u is `aspect` units of v long. Lines drawn from it keep their width where the noise is
 * flat, where |n| alone would swell into blobs. */
static double fbm_zero_dist_xy(double u, double v, int pu, int pv, double aspect, int octaves, double gain,
                               uint32_t seed)
{
    const double e = 1.0 / 8192.0;
    double n = fbm_xy(u, v, pu, pv, octaves, gain, seed);
    double gx = fbm_xy(u + e, v, pu, pv, octaves, gain, seed) - fbm_xy(u - e, v, pu, pv, octaves, gain, seed);
    double gy = fbm_xy(u, v + e, pu, pv, octaves, gain, seed) - fbm_xy(u, v - e, pu, pv, octaves, gain, seed);
    gx /= aspect;
    return fabs(n) * 2.0 * e / sqrt(gx * gx + gy * gy + 1e-18);
}

static double fbm_zero_dist(double u, double v, int period, int octaves, double gain, uint32_t seed)
{
    return fbm_zero_dist_xy(u, v, period, period, 1.0, octaves, gain, seed);
}

/* Cellular (Worley) noise on a jittered grid of px by py cells in lattice coordinates. */
typedef struct cell {
    double f1, f2;  /* distances to the nearest and second nearest points, in cells */
    double dx, dy;  /* offset from the nearest point to the sample */
    uint32_t id;    /* hash of the nearest cell, stable across the wrap */
} cell;

static cell worley(double x, double y, int px, int py, double jitter, uint32_t seed)
{
    int32_t ix = (int32_t)floor(x), iy = (int32_t)floor(y);
    double b1 = 1e30, b2 = 1e30;
    cell c = {0};
    for (int j = -2; j <= 2; j++) {
        for (int i = -2; i <= 2; i++) {
            uint32_t h = hash3(wrapi(ix + i, px), wrapi(iy + j, py), seed);
            double cx = ix + i + 0.5 + jitter * (hash01(h, 2) - 0.5);
            double cy = iy + j + 0.5 + jitter * (hash01(h, 3) - 0.5);
            double dx = x - cx, dy = y - cy, d2 = dx * dx + dy * dy;
            if (d2 < b1) {
                b2 = b1;
                b1 = d2;
                c.dx = dx;
                c.dy = dy;
                c.id = h;
            } else if (d2 < b2) {
                b2 = d2;
            }
        }
    }
    c.f1 = sqrt(b1);
    c.f2 = sqrt(b2);
    return c;
}

static cell worley_uv(double u, double v, int cells, double jitter, uint32_t seed)
{
    return worley(u * cells, v * cells, cells, cells, jitter, seed);
}

/* Thin lines along the zero set of a noise value n: 1 on the line, 0 beyond width w. */
static double line_of(double n, double w) { return 1.0 - smoothstep(0.0, w, fabs(n)); }

/* Round spots, at most one per cell (a `density` share of the cells has one), radii between
 * rmin and rmax cells (at most 1), edges soft over the outer `soft` share of the radius. Unlike
 * the nearest point of worley(), a spot is never clipped by a neighbouring cell: every spot in
 * reach is tested and the one covering the sample most wins. */
typedef struct spot {
    double cover;  /* 0 outside .. 1 inside */
    double d, r;   /* distance from the spot's centre and its radius, in cells */
    double dx, dy; /* offset from the centre to the sample */
    uint32_t id;
} spot;

static spot spots_uv(double u, double v, int cells, double density, double rmin, double rmax, double soft,
                     uint32_t seed)
{
    double x = u * cells, y = v * cells;
    int32_t ix = (int32_t)floor(x), iy = (int32_t)floor(y);
    spot best = {0.0, 1.0, 1.0, 0.0, 0.0, 0};
    for (int j = -2; j <= 2; j++) {
        for (int i = -2; i <= 2; i++) {
            uint32_t h = hash3(wrapi(ix + i, cells), wrapi(iy + j, cells), seed);
            if (hash01(h, 7) >= density)
                continue;
            double r = rmin + (rmax - rmin) * hash01(h, 8);
            double dx = x - (ix + i + 0.15 + 0.7 * hash01(h, 2)), dy = y - (iy + j + 0.15 + 0.7 * hash01(h, 3));
            double d = sqrt(dx * dx + dy * dy);
            double cover = 1.0 - smoothstep(r * (1.0 - soft), r, d);
            if (cover > best.cover || (cover > 0.0 && cover == best.cover && d / r < best.d / best.r))
                best = (spot){cover, d, r, dx, dy, h};
        }
    }
    return best;
}

/* ------------------------------------------------------------------------------------------ */
/* Images.                                                                                     */

typedef struct image {
    int w, h, ch; /* ch: 1 grey, 3 RGB, 4 RGBA */
    unsigned char *px;
} image;

static unsigned char to_u8(double x) { return (unsigned char)floor(clamp01(x) * 255.0 + 0.5); }

static void put_rgba(image *img, int x, int y, rgb c, double a)
{
    unsigned char *p = img->px + ((size_t)y * img->w + x) * img->ch;
    if (img->ch == 1) {
        p[0] = to_u8(a);
        return;
    }
    p[0] = to_u8(c.r);
    p[1] = to_u8(c.g);
    p[2] = to_u8(c.b);
    if (img->ch == 4)
        p[3] = to_u8(a);
}

/* Pixel centres in uv. */
static double pu(const image *img, int x) { return (x + 0.5) / img->w; }
static double pv(const image *img, int y) { return (y + 0.5) / img->h; }

/* A tangent-space normal map from a height field sampled at pixel centres; `slope` scales the
 * per-pixel height differences (heights are roughly 0..1). Differences wrap, like the noise.
 * Green points up the image, against the row index, hence +hy. */
static void normals_from_height(image *img, const double *height, double slope)
{
    int w = img->w, h = img->h;
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            double hx = height[(size_t)y * w + (x + 1) % w] - height[(size_t)y * w + (x + w - 1) % w];
            double hy = height[(size_t)((y + 1) % h) * w + x] - height[(size_t)((y + h - 1) % h) * w + x];
            double nx = -0.5 * slope * hx, ny = 0.5 * slope * hy, nz = 1.0;
            double inv = 1.0 / sqrt(nx * nx + ny * ny + nz * nz);
            put_rgba(img, x, y, (rgb){nx * inv * 0.5 + 0.5, ny * inv * 0.5 + 0.5, nz * inv * 0.5 + 0.5}, 1.0);
        }
    }
}

typedef double (*height_fn)(double u, double v);

static int normal_map(image *img, height_fn fn, double slope)
{
    double *hgt = malloc(sizeof(double) * (size_t)img->w * img->h);
    if (!hgt)
        return -1;
    for (int y = 0; y < img->h; y++)
        for (int x = 0; x < img->w; x++)
            hgt[(size_t)y * img->w + x] = fn(pu(img, x), pv(img, y));
    normals_from_height(img, hgt, slope);
    free(hgt);
    return 0;
}

/* ------------------------------------------------------------------------------------------ */
/* heart: the talk's two-layer example. The membrane's vessels and fat are shared by its base  */
/* map and its normal map, so the bumps sit on the painted vessels.                            */

/* The built-in heart and sphere wrap u once around and run v from pole to pole, so on them one
 * unit of u is twice as long as one unit of v. The heart's textures are drawn for that: their
 * noise has twice the periods along u (features come out round on the mesh), and the membrane's
 * maps are twice as wide as tall, so texels are square on the surface. */
enum { HEART_ASPECT = 2 };

static double hfbm(double u, double v, int period, int octaves, double gain, uint32_t seed)
{
    return fbm_xy(u, v, HEART_ASPECT * period, period, octaves, gain, seed);
}

/* Distance to the zero set of hfbm(), in units of v. */
static double hzero(double u, double v, int period, int octaves, double gain, uint32_t seed)
{
    return fbm_zero_dist_xy(u, v, HEART_ASPECT * period, period, HEART_ASPECT, octaves, gain, seed);
}

static double hvnoise(double u, double v, int period, uint32_t seed)
{
    return vnoise(u * HEART_ASPECT * period, v * period, HEART_ASPECT * period, period, seed);
}

typedef struct heart_fields {
    double tissue;  /* 0..1 mottling of the translucent tissue */
    double vessel1; /* large vessels, 0..1 */
    double vessel2; /* medium vessels */
    double capill;  /* capillaries */
    double fat;     /* fat along the large vessels, 0..1 */
    double lobule;  /* rounded fat lobules, 0 between them .. 1 at their centres */
    double venous;  /* 0 arterial red .. 1 venous purple */
    double near1;   /* 1 on a large vessel's axis, falling to 0 a little beyond its wall */
} heart_fields;

/* Widths below are half widths in units of v (the membrane maps have 512 texels per unit). */
static heart_fields heart_eval(double u, double v)
{
    heart_fields f;
    double wu = u + 0.0175 * hfbm(u, v, 3, 4, 0.5, 11);
    double wv = v + 0.035 * hfbm(u, v, 3, 4, 0.5, 12);
    /* Two families of large vessels; the second is masked off in places, so its vessels end
     * on the first like branches. */
    double d1 = hzero(wu, wv, 2, 3, 0.45, 13), d1b = hzero(wu, wv, 2, 3, 0.45, 24);
    double mask1b = smoothstep(-0.1, 0.2, hfbm(u, v, 2, 2, 0.5, 25));
    double width1 = 0.0045 + 0.0055 * hvnoise(u, v, 5, 14);
    f.vessel1 = maxd(line_of(d1, width1), line_of(d1b, 0.8 * width1) * mask1b);
    f.near1 = maxd(line_of(d1, 0.012), line_of(d1b, 0.010) * mask1b);
    double fatband = maxd(line_of(d1, 0.035), line_of(d1b, 0.028) * mask1b);
    f.vessel2 = maxd(line_of(hzero(wu, wv, 5, 3, 0.5, 15), 0.0036) * smoothstep(-0.35, 0.15, hfbm(u, v, 2, 2, 0.5, 16)),
                     line_of(hzero(wu, wv, 4, 3, 0.5, 26), 0.0032) * smoothstep(0.0, 0.3, hfbm(u, v, 3, 2, 0.5, 27)));
    f.capill = line_of(hzero(wu, wv, 12, 2, 0.5, 17), 0.0016) * smoothstep(0.3, 0.8, hvnoise(u, v, 6, 18));
    /* Fat hugs the large vessels in some stretches, as lumps. */
    cell lob = worley(wu * HEART_ASPECT * 22, wv * 22, HEART_ASPECT * 22, 22, 0.7, 19);
    double t = lob.f1 / (lob.f1 + lob.f2); /* 0 at a lobule's centre, 0.5 on its edge */
    f.lobule = 1.0 - 4.0 * t * t;
    double stretch = smoothstep(-0.2, 0.2, hfbm(u, v, 3, 2, 0.5, 20));
    f.fat = smoothstep(0.3, 0.6, fatband * stretch * (0.75 + 0.35 * f.lobule));
    f.tissue = clamp01(hfbm(u, v, 6, 5, 0.55, 21) * 0.6 + 0.5);
    f.venous = smoothstep(-0.2, 0.2, hfbm(u, v, 2, 2, 0.5, 22));
    return f;
}

static int gen_heart_membrane(image *img)
{
    const rgb tissue_a = {0.80, 0.42, 0.44}, tissue_b = {0.92, 0.62, 0.62};
    const rgb artery = {0.60, 0.06, 0.10}, vein = {0.34, 0.09, 0.26};
    const rgb capcol = {0.80, 0.28, 0.34}, fatcol = {0.97, 0.86, 0.58};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            heart_fields f = heart_eval(u, v);
            double speck = hvnoise(u, v, 96, 23);
            rgb c = mixc(tissue_a, tissue_b, f.tissue);
            c = scalec(c, 0.94 + 0.08 * speck);
            c = mixc(c, capcol, 0.4 * f.capill);
            c = mixc(c, scalec(fatcol, 0.9 + 0.1 * f.lobule), f.fat);
            rgb vcol = mixc(artery, vein, f.venous);
            c = mixc(c, mixc(vcol, capcol, 0.25), 0.85 * f.vessel2);
            c = mixc(c, vcol, f.vessel1);
            /* Mostly clear tissue; vessels and fat are opaque enough to hide the muscle. */
            double a = 0.06 + 0.12 * f.tissue + 0.03 * speck;
            a = maxd(a, 0.45 * f.capill);
            a = maxd(a, 0.85 * f.vessel2);
            a = maxd(a, 0.96 * f.fat);
            a = maxd(a, f.vessel1);
            put_rgba(img, x, y, c, a);
        }
    }
    return 0;
}

static double heart_membrane_height(double u, double v)
{
    heart_fields f = heart_eval(u, v);
    /* Fine wrinkles: ridges of noise stretched along u, warped so they meander. */
    double wu = u + 0.025 * hfbm(u, v, 4, 2, 0.5, 31);
    double wrinkle = 1.0 - fabs(gnoise(wu * 16, v * 40, 16, 40, 32));
    wrinkle = wrinkle * wrinkle * smoothstep(0.2, 0.8, hvnoise(u, v, 4, 33));
    double bumps = hfbm(u, v, 48, 3, 0.5, 34);
    double vessel = smoothstep(0.0, 1.0, f.near1);
    return 0.45 * vessel * vessel + 0.25 * f.vessel2 + 0.25 * f.fat * f.lobule + 0.16 * wrinkle + 0.08 * bumps;
}

static int gen_heart_membrane_n(image *img) { return normal_map(img, heart_membrane_height, 2.0 * img->h / 512.0); }

/* Muscle fibres run along a diagonal. With x = HEART_ASPECT * u = 2u (square units on the mesh),
 * noise in rotated coordinates a = K*(2x+y) (across the fibres) and b = M*(-x+2y) (along them)
 * is still periodic over the unit square when its lattice periods divide the steps of a and b
 * for a step of one in u or v: 4K and K for a, 2M for b. */
enum { MUSCLE_K = 24, MUSCLE_M = 2, MUSCLE_FASCICLE = 6 }; /* fascicles six fibres across */

typedef struct muscle_fields {
    double fibre;    /* -1..1 across one fibre */
    double shade;    /* per fibre brightness, 0..1 */
    double septum;   /* 1 on the connective tissue between fascicles */
    double fascicle; /* 0 at a fascicle's edge .. 1 inside */
    double bundle;   /* per fascicle brightness, 0..1 */
    double blotch;   /* large-scale colour variation */
} muscle_fields;

static muscle_fields muscle_eval(double u, double v)
{
    muscle_fields f;
    double warp = 1.8 * hfbm(u, v, 3, 3, 0.5, 41) + 0.35 * hfbm(u, v, 12, 2, 0.5, 45);
    double x = HEART_ASPECT * u;
    double a = MUSCLE_K * (2.0 * x + v) + warp;
    double b = MUSCLE_M * (-x + 2.0 * v);
    f.fibre = wave(a);
    f.shade = vnoise(a, b * 8.0, MUSCLE_K, MUSCLE_M * 8, 42);
    /* Fascicles: the zero set of a slow wave across the fibres puts a septum every
     * MUSCLE_FASCICLE fibres; noise in (a, b) makes the septa wander, merge and split. */
    double c = a / (2.0 * MUSCLE_FASCICLE);
    c += 0.2 * gnoise(c * 2.0, b, MUSCLE_K / MUSCLE_FASCICLE, MUSCLE_M, 43);
    double s = wave(c);
    f.septum = line_of(s, 0.45);
    f.fascicle = smoothstep(0.0, 0.9, fabs(s));
    /* Each bundle a little lighter or darker; the index wraps with the steps of 2c. */
    f.bundle = hash01(hash3(wrapi((int32_t)floor(2.0 * c), MUSCLE_K / MUSCLE_FASCICLE), 0, 46), 1);
    f.blotch = hfbm(u, v, 3, 3, 0.5, 44) * 0.5 + 0.5;
    return f;
}

static int gen_heart_muscle(image *img)
{
    const rgb gap = {0.28, 0.03, 0.05}, red_a = {0.50, 0.06, 0.08}, red_b = {0.70, 0.15, 0.14};
    const rgb septcol = {0.58, 0.22, 0.22};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            muscle_fields f = muscle_eval(u, v);
            double ridge = 0.5 + 0.5 * f.fibre;
            rgb c = mixc(red_a, red_b, 0.4 * f.shade + 0.3 * f.blotch + 0.3 * f.bundle);
            c = mixc(gap, c, 0.35 + 0.65 * smoothstep(0.0, 0.6, ridge));
            c = mixc(c, septcol, 0.5 * f.septum);
            c = scalec(c, 0.8 + 0.35 * f.blotch);
            put_rgba(img, x, y, c, 1.0);
        }
    }
    return 0;
}

static double heart_muscle_height(double u, double v)
{
    muscle_fields f = muscle_eval(u, v);
    /* Fascicle domes only: single fibres are finer than this 256-texel map can hold. */
    return f.fascicle * (0.8 + 0.2 * f.bundle) + 0.1 * f.blotch;
}

static int gen_heart_muscle_n(image *img) { return normal_map(img, heart_muscle_height, 1.2 * img->w / 256.0); }

/* ------------------------------------------------------------------------------------------ */
/* skin: epidermis (pores, freckles), dermis (capillaries), subcutis (fat lobules).            */

static double skin_pores_height(double u, double v)
{
    spot p = spots_uv(u, v, 26, 0.7, 0.15, 0.28, 1.0, 51);
    /* The polygonal micro-relief of skin: shallow furrows between irregular plateaus. */
    double wu = u + 0.02 * fbm(u, v, 4, 2, 0.5, 52), wv = v + 0.02 * fbm(u, v, 4, 2, 0.5, 53);
    cell c = worley_uv(wu, wv, 12, 0.7, 55);
    double furrow = line_of(c.f2 - c.f1, 0.08);
    double fine = line_of(fbm(wu, wv, 10, 2, 0.5, 56), 0.03);
    double bumps = fbm(u, v, 32, 3, 0.5, 54);
    return 0.12 * bumps - 0.7 * p.cover * p.cover - 0.25 * furrow - 0.12 * fine;
}

static int gen_skin_pores_n(image *img) { return normal_map(img, skin_pores_height, 1.6); }

static int gen_skin_epidermis(image *img)
{
    const rgb pale = {0.95, 0.83, 0.74}, warm = {0.90, 0.74, 0.64}, freckle = {0.72, 0.46, 0.30};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double m = fbm(u, v, 5, 5, 0.55, 61) * 0.5 + 0.5;
            /* Freckles cluster where a low-frequency mask is high. */
            double cluster = smoothstep(-0.1, 0.4, fbm(u, v, 3, 2, 0.5, 63));
            spot s = spots_uv(u, v, 14, 0.8 * cluster, 0.25, 0.5, 0.6, 62);
            double fr = s.cover * (0.5 + 0.5 * hash01(s.id, 6));
            rgb col = mixc(pale, warm, m);
            col = mixc(col, freckle, 0.8 * fr);
            put_rgba(img, x, y, col, 0.10 + 0.08 * m + 0.3 * fr);
        }
    }
    return 0;
}

static int gen_skin_dermis(image *img)
{
    const rgb flesh_a = {0.86, 0.50, 0.45}, flesh_b = {0.93, 0.60, 0.54}, capcol = {0.78, 0.22, 0.22};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double wu = u + 0.04 * fbm(u, v, 4, 3, 0.5, 71), wv = v + 0.04 * fbm(u, v, 4, 3, 0.5, 72);
            double cap1 = line_of(fbm_zero_dist(wu, wv, 4, 3, 0.5, 73), 0.006);
            double cap2 = line_of(fbm_zero_dist(wu, wv, 10, 2, 0.5, 74), 0.0045) * 0.6;
            double cap = maxd(cap1, cap2);
            double m = fbm(u, v, 8, 4, 0.5, 75) * 0.5 + 0.5;
            spot pap = spots_uv(u, v, 36, 0.8, 0.25, 0.35, 1.0, 76); /* dermal papillae: faint blush */
            rgb col = mixc(flesh_a, flesh_b, m);
            col = mixc(col, capcol, 0.12 * pap.cover);
            col = mixc(col, capcol, cap);
            put_rgba(img, x, y, col, 0.28 + 0.1 * m + 0.4 * cap);
        }
    }
    return 0;
}

static int gen_skin_subcutis(image *img)
{
    const rgb fat_a = {0.95, 0.80, 0.46}, fat_b = {0.99, 0.91, 0.64}, septcol = {0.86, 0.52, 0.42};
    const rgb vessel = {0.62, 0.12, 0.14};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double wu = u + 0.02 * fbm(u, v, 6, 2, 0.5, 81), wv = v + 0.02 * fbm(u, v, 6, 2, 0.5, 82);
            cell c = worley_uv(wu, wv, 9, 0.7, 83);
            double edge = c.f2 - c.f1;
            double sept = line_of(edge, 0.09);
            double dome = smoothstep(0.0, 0.6, edge);
            /* Each lobule is a cluster of small round fat cells, lit a little like beads. */
            cell s = worley_uv(wu, wv, 48, 0.7, 84);
            double t = s.f1 / (s.f1 + s.f2);
            double bead = 1.0 - 4.0 * t * t;
            rgb col = mixc(fat_a, fat_b, 0.4 * hash01(c.id, 4) + 0.3 * dome + 0.3 * bead);
            col = mixc(col, septcol, sept);
            col = mixc(col, vessel, line_of(edge, 0.025) * (hash01(c.id, 5) < 0.5 ? 0.8 : 0.0));
            put_rgba(img, x, y, col, 1.0);
        }
    }
    return 0;
}

/* ------------------------------------------------------------------------------------------ */
/* alien: scaled green skin, purple spots, glowing veins, cells with nuclei, a marbled core.   */

enum { ALIEN_SCALES = 14 };

static double alien_scales_height(double u, double v)
{
    cell c = worley_uv(u, v, ALIEN_SCALES, 0.7, 91);
    double t = c.f1 / (c.f1 + c.f2);
    double dome = 1.0 - 4.0 * t * t;
    return dome * (0.8 + 0.2 * hash01(c.id, 4)) + 0.05 * fbm(u, v, 40, 2, 0.5, 92);
}

static int gen_alien_scales_n(image *img) { return normal_map(img, alien_scales_height, 2.4); }

static int gen_alien_skin(image *img)
{
    const rgb teal = {0.10, 0.80, 0.60}, lime = {0.60, 1.00, 0.25}, edge = {0.03, 0.30, 0.22};
    const rgb sheen = {0.55, 0.30, 0.92};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            cell c = worley_uv(u, v, ALIEN_SCALES, 0.7, 91);
            double e = line_of(c.f2 - c.f1, 0.14);
            double centre = 1.0 - smoothstep(0.0, 0.45, c.f1);
            rgb col = mixc(teal, lime, hash01(c.id, 5));
            col = mixc(col, sheen, 0.3 * smoothstep(0.1, 0.5, fbm(u, v, 3, 3, 0.5, 93)));
            col = mixc(col, edge, e);
            /* Scales are windows: clear in the middle, opaque at the rims. */
            put_rgba(img, x, y, col, 0.24 - 0.16 * centre + 0.7 * e);
        }
    }
    return 0;
}

static int gen_alien_spots(image *img)
{
    const rgb core = {0.98, 0.48, 1.00}, spotcol = {0.72, 0.14, 0.86}, ring = {0.28, 0.04, 0.45};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            spot s = spots_uv(u, v, 7, 0.65, 0.25, 0.55, 0.08, 101);
            double k = s.d / s.r;
            double rim = s.cover * smoothstep(0.72, 0.86, k);
            double hot = 1.0 - smoothstep(0.0, 0.6, k);
            rgb col = mixc(spotcol, core, hot);
            col = mixc(col, ring, rim);
            put_rgba(img, x, y, col, 0.95 * s.cover);
        }
    }
    return 0;
}

static int gen_alien_veins(image *img)
{
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double wu = u + 0.05 * fbm(u, v, 3, 3, 0.5, 111), wv = v + 0.05 * fbm(u, v, 3, 3, 0.5, 112);
            double big = line_of(fbm_zero_dist(wu, wv, 3, 3, 0.5, 113), 0.006);
            double fine = line_of(fbm_zero_dist(wu, wv, 8, 2, 0.5, 114), 0.0035);
            double pulse = 0.6 + 0.4 * vnoise(u * 8, v * 8, 8, 8, 115);
            put_rgba(img, x, y, (rgb){0, 0, 0}, 0.02 + 0.95 * maxd(big, 0.7 * fine * pulse));
        }
    }
    return 0;
}

static int gen_alien_cells(image *img)
{
    const rgb cyto = {0.36, 0.14, 0.62}, membrane = {0.30, 0.95, 0.80}, nucleus = {0.86, 1.00, 0.30};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double wu = u + 0.015 * fbm(u, v, 8, 2, 0.5, 121);
            cell c = worley_uv(wu, v, 8, 0.7, 122);
            double mem = line_of(c.f2 - c.f1, 0.08);
            double r = 0.14 + 0.10 * hash01(c.id, 4); /* within its own cell: never clipped */
            double nuc = 1.0 - smoothstep(r * 0.7, r, c.f1);
            rgb col = mixc(cyto, membrane, mem);
            col = mixc(col, nucleus, nuc);
            put_rgba(img, x, y, col, maxd(0.3 + 0.1 * hash01(c.id, 5), maxd(0.9 * mem, nuc)));
        }
    }
    return 0;
}

static int gen_alien_core(image *img)
{
    const rgb deep = {0.16, 0.03, 0.28}, teal = {0.00, 0.50, 0.48}, glow = {0.88, 0.24, 0.74};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double wu = u + 0.12 * fbm(u, v, 2, 4, 0.5, 131), wv = v + 0.12 * fbm(u, v, 2, 4, 0.5, 132);
            double t = wave(4.0 * fbm(wu, wv, 2, 4, 0.5, 133) + 0.4 * fbm(u, v, 6, 2, 0.5, 134));
            rgb col = mixc(deep, teal, smoothstep(-0.2, 0.9, t));
            spot s = spots_uv(wu, wv, 10, 0.3, 0.15, 0.35, 1.0, 135);
            col = mixc(col, glow, s.cover * s.cover);
            put_rgba(img, x, y, col, 1.0);
        }
    }
    return 0;
}

/* ------------------------------------------------------------------------------------------ */
/* jelly: a clear gel with specks, bubbles and strands over a pebble bed.                      */

static double jelly_surface_height(double u, double v)
{
    return fbm(u, v, 3, 4, 0.45, 141) + 0.15 * fbm(u, v, 16, 2, 0.5, 142);
}

static int gen_jelly_surface_n(image *img) { return normal_map(img, jelly_surface_height, 6.0 * img->w / 256.0); }

static int gen_jelly_specks(image *img)
{
    const rgb gold = {1.00, 0.88, 0.62}, white = {0.92, 0.96, 1.00};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            spot s = spots_uv(u, v, 28, 0.3, 0.15, 0.35, 0.6, 151);
            /* Colour everywhere, not only under the specks, so filtered edges keep their hue. */
            rgb col = mixc(white, gold, hash01(s.id, 6));
            put_rgba(img, x, y, col, 0.9 * s.cover);
        }
    }
    return 0;
}

static int gen_jelly_bubbles(image *img)
{
    const rgb rimcol = {0.82, 0.96, 1.00}, white = {1.0, 1.0, 1.0};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            spot s = spots_uv(u, v, 6, 0.55, 0.12, 0.4, 0.06, 161);
            double k = s.d / s.r;
            double rim = s.cover * smoothstep(0.72, 0.97, k);
            /* A highlight towards the upper left, where the light is reflected. */
            double hx = s.dx + 0.4 * s.r, hy = s.dy + 0.4 * s.r;
            double hl = s.cover * (1.0 - smoothstep(0.0, 0.22 * s.r, sqrt(hx * hx + hy * hy)));
            double a = maxd(0.04 * s.cover + 0.65 * rim, 0.95 * hl);
            put_rgba(img, x, y, mixc(rimcol, white, hl), a);
        }
    }
    return 0;
}

static int gen_jelly_strands(image *img)
{
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double wu = u + 0.08 * fbm(u, v, 2, 3, 0.5, 171), wv = v + 0.08 * fbm(u, v, 2, 3, 0.5, 172);
            double s = line_of(fbm_zero_dist(wu, wv, 4, 3, 0.5, 173), 0.0035);
            double mask = smoothstep(-0.2, 0.2, fbm(u, v, 3, 2, 0.5, 174));
            put_rgba(img, x, y, (rgb){0, 0, 0}, 0.85 * s * mask);
        }
    }
    return 0;
}

static int gen_jelly_bed(image *img)
{
    static const rgb palette[4] = {{0.95, 0.45, 0.35}, {0.96, 0.70, 0.32}, {0.90, 0.50, 0.68}, {0.98, 0.85, 0.70}};
    const rgb gap = {0.22, 0.10, 0.14};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double wu = u + 0.02 * fbm(u, v, 5, 2, 0.5, 181), wv = v + 0.02 * fbm(u, v, 5, 2, 0.5, 182);
            cell c = worley_uv(wu, wv, 20, 0.7, 183);
            double edge = smoothstep(0.0, 0.3, c.f2 - c.f1);
            double t = c.f1 / (c.f1 + c.f2);
            double dome = 1.0 - 4.0 * t * t;
            /* Pebbles lit from the upper left. */
            double shade = 0.75 + 0.25 * smoothstep(-0.6, 0.6, -(c.dx + c.dy)) * dome;
            rgb col = scalec(palette[c.id >> 30], shade * (0.9 + 0.1 * vnoise(u * 64, v * 64, 64, 64, 184)));
            put_rgba(img, x, y, mixc(gap, col, edge), 1.0);
        }
    }
    return 0;
}

/* ------------------------------------------------------------------------------------------ */
/* deep32: textures shared by many thin layers.                                                */

static int gen_deep_bands(image *img)
{
    static const rgb palette[5] = {
        {0.90, 0.85, 0.78}, {0.55, 0.70, 0.85}, {0.35, 0.45, 0.70}, {0.80, 0.60, 0.75}, {0.95, 0.90, 0.95}};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            double band = 12.0 * fbm(u, v, 2, 4, 0.5, 191) + 0.45 * fbm(u, v, 16, 2, 0.5, 192);
            int32_t k = (int32_t)floor(band);
            double t = band - floor(band);
            double edge = smoothstep(0.0, 0.15, t) * (1.0 - smoothstep(0.85, 1.0, t));
            double a = (0.25 + 0.5 * hash01(hash3(k, 0, 193), 1)) * (0.4 + 0.6 * edge);
            put_rgba(img, x, y, palette[wrapi(k, 5)], a);
        }
    }
    return 0;
}

static int gen_deep_dots(image *img)
{
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            spot s = spots_uv(u, v, 16, 0.8, 0.15, 0.3, 0.3, 201);
            put_rgba(img, x, y, (rgb){0, 0, 0}, s.cover);
        }
    }
    return 0;
}

/* ------------------------------------------------------------------------------------------ */
/* The texture list.                                                                           */

typedef struct texture_def {
    const char *file;
    int w, h, channels;
    int (*gen)(image *img);
    const char *what;
} texture_def;

static const texture_def textures[] = {
    {"heart_membrane.png", 1024, 512, 4, gen_heart_membrane, "heart outer membrane: sRGB tissue, vessels, fat; alpha opacity"},
    {"heart_membrane_n.png", 1024, 512, 3, gen_heart_membrane_n, "heart membrane normals: vessels, fat, wrinkles, bumps"},
    {"heart_muscle.png", 512, 512, 3, gen_heart_muscle, "heart muscle: red fibres in fascicles"},
    {"heart_muscle_n.png", 256, 256, 3, gen_heart_muscle_n, "heart muscle normals"},
    {"skin_pores_n.png", 256, 256, 3, gen_skin_pores_n, "epidermis normals: pores, micro-relief"},
    {"skin_epidermis.png", 256, 256, 4, gen_skin_epidermis, "epidermis: pale, freckles; alpha opacity"},
    {"skin_dermis.png", 256, 256, 4, gen_skin_dermis, "dermis: flesh, capillaries; alpha opacity"},
    {"skin_subcutis.png", 256, 256, 3, gen_skin_subcutis, "subcutis: fat lobules and septa"},
    {"alien_scales_n.png", 256, 256, 3, gen_alien_scales_n, "alien scale normals"},
    {"alien_skin.png", 256, 256, 4, gen_alien_skin, "alien scales: greens; alpha opaque edges"},
    {"alien_spots.png", 256, 256, 4, gen_alien_spots, "alien purple spots; alpha opacity"},
    {"alien_veins.png", 256, 256, 1, gen_alien_veins, "alien vein network opacity (grey)"},
    {"alien_cells.png", 256, 256, 4, gen_alien_cells, "alien cells, membranes, nuclei; alpha opacity"},
    {"alien_core.png", 256, 256, 3, gen_alien_core, "alien marbled core"},
    {"jelly_surface_n.png", 128, 128, 3, gen_jelly_surface_n, "gentle wobble normals"},
    {"jelly_specks.png", 256, 256, 4, gen_jelly_specks, "sparse specks; alpha opacity"},
    {"jelly_bubbles.png", 256, 256, 4, gen_jelly_bubbles, "bubbles with rims and highlights; alpha opacity"},
    {"jelly_strands.png", 256, 256, 1, gen_jelly_strands, "sparse filaments opacity (grey)"},
    {"jelly_bed.png", 256, 256, 3, gen_jelly_bed, "pebble bed"},
    {"deep_bands.png", 256, 256, 4, gen_deep_bands, "agate bands; alpha opacity"},
    {"deep_dots.png", 256, 256, 1, gen_deep_dots, "dot grid opacity (grey)"},
};
enum { TEXTURE_COUNT = sizeof textures / sizeof textures[0] };

/* ------------------------------------------------------------------------------------------ */
/* PNG encoding: 8-bit, no interlace, every row with the Up filter or every row unfiltered,    */
/* whichever compresses smaller. The same pixels always give the same bytes.                   */

typedef struct buffer {
    unsigned char *data;
    size_t len, cap;
} buffer;

static int buf_reserve(buffer *b, size_t extra)
{
    if (b->len + extra <= b->cap)
        return 0;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + extra)
        cap *= 2;
    unsigned char *p = realloc(b->data, cap);
    if (!p)
        return -1;
    b->data = p;
    b->cap = cap;
    return 0;
}

static int buf_put(buffer *b, const void *data, size_t len)
{
    if (buf_reserve(b, len))
        return -1;
    memcpy(b->data + b->len, data, len);
    b->len += len;
    return 0;
}

static int buf_put32(buffer *b, uint32_t v)
{
    unsigned char be[4] = {(unsigned char)(v >> 24), (unsigned char)(v >> 16), (unsigned char)(v >> 8),
                           (unsigned char)v};
    return buf_put(b, be, 4);
}

static int put_chunk(buffer *b, const char type[4], const unsigned char *data, size_t len)
{
    uLong crc = crc32(0L, (const Bytef *)type, 4);
    if (len)
        crc = crc32(crc, data, (uInt)len);
    if (buf_put32(b, (uint32_t)len) || buf_put(b, type, 4) || (len && buf_put(b, data, len)))
        return -1;
    return buf_put32(b, (uint32_t)crc);
}

/* Filtered scanlines (filter byte + row) compressed with zlib; NULL on failure. */
static unsigned char *deflate_rows(const image *img, int up, uLongf *out_len)
{
    size_t stride = (size_t)img->w * img->ch, raw_len = (stride + 1) * img->h;
    unsigned char *raw = malloc(raw_len);
    uLongf cap = compressBound((uLong)raw_len);
    unsigned char *z = malloc(cap);
    if (!raw || !z)
        goto fail;
    for (int y = 0; y < img->h; y++) {
        unsigned char *dst = raw + (stride + 1) * y;
        const unsigned char *row = img->px + stride * y;
        dst[0] = up ? 2 : 0;
        for (size_t i = 0; i < stride; i++)
            dst[1 + i] = (unsigned char)(row[i] - (up && y > 0 ? row[i - stride] : 0));
    }
    if (compress2(z, &cap, raw, (uLong)raw_len, 9) != Z_OK)
        goto fail;
    free(raw);
    *out_len = cap;
    return z;
fail:
    free(raw);
    free(z);
    return NULL;
}

static int png_encode(const image *img, buffer *out)
{
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char colour_type[5] = {0, 0, 0, 2, 6}; /* by channel count */
    unsigned char ihdr[13];
    uLongf len_none = 0, len_up = 0;
    unsigned char *none = deflate_rows(img, 0, &len_none), *up = deflate_rows(img, 1, &len_up);
    int rc = -1;
    if (!none || !up)
        goto done;
    for (int i = 0; i < 4; i++) {
        ihdr[i] = (unsigned char)((uint32_t)img->w >> (24 - 8 * i));
        ihdr[4 + i] = (unsigned char)((uint32_t)img->h >> (24 - 8 * i));
    }
    ihdr[8] = 8; /* bit depth */
    ihdr[9] = colour_type[img->ch];
    ihdr[10] = ihdr[11] = ihdr[12] = 0; /* deflate, adaptive filtering, no interlace */
    int use_up = len_up < len_none;
    if (buf_put(out, signature, 8) || put_chunk(out, "IHDR", ihdr, 13) ||
        put_chunk(out, "IDAT", use_up ? up : none, use_up ? len_up : len_none) || put_chunk(out, "IEND", NULL, 0))
        goto done;
    rc = 0;
done:
    free(none);
    free(up);
    return rc;
}

/* Reads back what png_encode wrote (chunk CRCs, header, inflated and unfiltered rows) and
 * compares it with the pixels, so the check also guards the encoder itself. */
static int png_verify(const buffer *png, const image *img)
{
    size_t stride = (size_t)img->w * img->ch, raw_len = (stride + 1) * img->h, pos = 8;
    buffer idat = {0};
    int rc = -1, seen_end = 0;
    unsigned char *raw = malloc(raw_len);
    if (!raw || png->len < 8 || memcmp(png->data, "\x89PNG\r\n\x1a\n", 8))
        goto done;
    while (pos + 12 <= png->len && !seen_end) {
        const unsigned char *p = png->data + pos;
        uint32_t len = (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
        if (pos + 12 + len > png->len)
            goto done;
        const unsigned char *q = p + 8 + len;
        uint32_t crc = (uint32_t)q[0] << 24 | (uint32_t)q[1] << 16 | (uint32_t)q[2] << 8 | q[3];
        if (crc32(0L, p + 4, len + 4) != crc)
            goto done;
        if (!memcmp(p + 4, "IHDR", 4)) {
            uint32_t w = (uint32_t)p[8] << 24 | (uint32_t)p[9] << 16 | (uint32_t)p[10] << 8 | p[11];
            uint32_t h = (uint32_t)p[12] << 24 | (uint32_t)p[13] << 16 | (uint32_t)p[14] << 8 | p[15];
            if (len != 13 || w != (uint32_t)img->w || h != (uint32_t)img->h || p[16] != 8)
                goto done;
        } else if (!memcmp(p + 4, "IDAT", 4)) {
            if (buf_put(&idat, p + 8, len))
                goto done;
        } else if (!memcmp(p + 4, "IEND", 4)) {
            seen_end = 1;
        }
        pos += 12 + len;
    }
    uLongf got = (uLongf)raw_len;
    if (!seen_end || pos != png->len || uncompress(raw, &got, idat.data, (uLong)idat.len) != Z_OK || got != raw_len)
        goto done;
    for (int y = 0; y < img->h; y++) {
        unsigned char *row = raw + (stride + 1) * y + 1;
        unsigned char filter = row[-1];
        if (filter != 0 && filter != 2)
            goto done;
        for (size_t i = 0; i < stride; i++) {
            unsigned char prev = filter == 2 && y > 0 ? img->px[stride * (y - 1) + i] : 0;
            if ((unsigned char)(row[i] + prev) != img->px[stride * y + i])
                goto done;
        }
    }
    rc = 0;
done:
    free(raw);
    free(idat.data);
    return rc;
}

/* ------------------------------------------------------------------------------------------ */
/* Driver.                                                                                     */

static int render_texture(const texture_def *t, image *img, buffer *png)
{
    img->w = t->w;
    img->h = t->h;
    img->ch = t->channels;
    img->px = calloc((size_t)t->w * t->h, (size_t)t->channels);
    if (!img->px || t->gen(img) || png_encode(img, png))
        return -1;
    return 0;
}

static int read_file(const char *path, buffer *out)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    unsigned char chunk[65536];
    size_t n;
    int rc = 0;
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) {
        if (buf_put(out, chunk, n)) {
            rc = -1;
            break;
        }
    }
    if (ferror(f))
        rc = -1;
    fclose(f);
    return rc;
}

static int write_file(const char *path, const buffer *b)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    size_t n = fwrite(b->data, 1, b->len, f);
    return fclose(f) != 0 || n != b->len ? -1 : 0;
}

static int is_generated(const char *name)
{
    for (int i = 0; i < TEXTURE_COUNT; i++)
        if (!strcmp(textures[i].file, name))
            return 1;
    return 0;
}

/* PNGs in dir that this program does not make: a renamed texture must not leave its old file. */
static int count_strays(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0; /* every texture is then reported missing */
    int strays = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name);
        if (n > 4 && !strcmp(e->d_name + n - 4, ".png") && !is_generated(e->d_name)) {
            fprintf(stderr, "%s/%s: not made by nacre_gentex (stale?)\n", dir, e->d_name);
            strays++;
        }
    }
    closedir(d);
    return strays;
}

static int wanted(const char *file, int argc, char **argv)
{
    if (argc == 0)
        return 1;
    for (int i = 0; i < argc; i++)
        if (!strcmp(argv[i], file))
            return 1;
    return 0;
}

static int run(const char *dir, int check, int argc, char **argv)
{
    int failures = 0;
    size_t total = 0;
    if (!check && mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "%s: cannot create: %s\n", dir, strerror(errno));
        return 1;
    }
    for (int i = 0; i < TEXTURE_COUNT; i++) {
        const texture_def *t = &textures[i];
        if (!wanted(t->file, argc, argv))
            continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, t->file);
        image img = {0};
        buffer png = {0}, disk = {0};
        if (render_texture(t, &img, &png) || png_verify(&png, &img)) {
            fprintf(stderr, "%s: generating or encoding failed\n", t->file);
            failures++;
        } else if (check) {
            if (read_file(path, &disk)) {
                fprintf(stderr, "%s: missing or unreadable\n", path);
                failures++;
            } else if (disk.len != png.len || memcmp(disk.data, png.data, png.len)) {
                fprintf(stderr, "%s: differs from the generator's output (%zu bytes on disk, %zu generated);"
                        " rebuild the regen-textures target\n", path, disk.len, png.len);
                failures++;
            }
        } else if (write_file(path, &png)) {
            fprintf(stderr, "%s: cannot write: %s\n", path, strerror(errno));
            failures++;
        }
        total += png.len;
        free(img.px);
        free(png.data);
        free(disk.data);
    }
    if (check && argc == 0)
        failures += count_strays(dir);
    if (failures)
        fprintf(stderr, "nacre_gentex: %d problem(s) in %s\n", failures, dir);
    else
        printf("nacre_gentex: %s %d textures, %zu bytes, in %s\n", check ? "checked" : "wrote",
               argc ? argc : TEXTURE_COUNT, total, dir);
    return failures ? 1 : 0;
}

static int usage(void)
{
    fprintf(stderr, "usage: nacre_gentex DIR [NAME.png...]\n"
                    "       nacre_gentex --check DIR\n"
                    "       nacre_gentex --list\n");
    return 2;
}

int main(int argc, char **argv)
{
    if (argc == 2 && !strcmp(argv[1], "--list")) {
        for (int i = 0; i < TEXTURE_COUNT; i++)
            printf("%-22s %4dx%-4d %s  %s\n", textures[i].file, textures[i].w, textures[i].h,
                   textures[i].channels == 1 ? "grey" : textures[i].channels == 3 ? "RGB " : "RGBA",
                   textures[i].what);
        return 0;
    }
    if (argc == 3 && !strcmp(argv[1], "--check"))
        return run(argv[2], 1, 0, NULL);
    if (argc >= 2 && argv[1][0] != '-') {
        for (int i = 2; i < argc; i++) {
            if (!is_generated(argv[i])) {
                fprintf(stderr, "%s: no such texture (see --list)\n", argv[i]);
                return 2;
            }
        }
        return run(argv[1], 0, argc - 2, argv + 2);
    }
    return usage();
}
