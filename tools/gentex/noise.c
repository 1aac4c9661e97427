/* Periodic noise: hashing, gradient and value noise, their fractal sums, cellular noise and
 * round spots. Lattice coordinates wrap with the given periods, so a pattern sampled at
 * (u * px, v * py) for integer px, py repeats exactly over the unit square. */
#include "gentex.h"

uint32_t hash3(int32_t x, int32_t y, uint32_t seed)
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
double hash01(uint32_t h, uint32_t salt)
{
    uint32_t v = hash3((int32_t)h, (int32_t)salt, 0x5bd1e995u);
    return (double)(v >> 8) * (1.0 / 16777216.0);
}

int32_t wrapi(int32_t i, int32_t p)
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
double gnoise(double x, double y, int px, int py, uint32_t seed)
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
double vnoise(double x, double y, int px, int py, uint32_t seed)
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
double fbm_xy(double u, double v, int pu, int pv, int octaves, double gain, uint32_t seed)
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

double fbm(double u, double v, int period, int octaves, double gain, uint32_t seed)
{
    return fbm_xy(u, v, period, period, octaves, gain, seed);
}

/* Distance to the zero set of fbm_xy(), to first order (|n| / |grad n|), in units of v when one
 * unit of u is `aspect` units of v long. Lines drawn from it keep their width where the noise is
 * flat, where |n| alone would swell into blobs. */
double fbm_zero_dist_xy(double u, double v, int pu, int pv, double aspect, int octaves, double gain,
                        uint32_t seed)
{
    const double e = 1.0 / 8192.0;
    double n = fbm_xy(u, v, pu, pv, octaves, gain, seed);
    double gx = fbm_xy(u + e, v, pu, pv, octaves, gain, seed) - fbm_xy(u - e, v, pu, pv, octaves, gain, seed);
    double gy = fbm_xy(u, v + e, pu, pv, octaves, gain, seed) - fbm_xy(u, v - e, pu, pv, octaves, gain, seed);
    gx /= aspect;
    return fabs(n) * 2.0 * e / sqrt(gx * gx + gy * gy + 1e-18);
}

double fbm_zero_dist(double u, double v, int period, int octaves, double gain, uint32_t seed)
{
    return fbm_zero_dist_xy(u, v, period, period, 1.0, octaves, gain, seed);
}

cell worley(double x, double y, int px, int py, double jitter, uint32_t seed)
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

cell worley_uv(double u, double v, int cells, double jitter, uint32_t seed)
{
    return worley(u * cells, v * cells, cells, cells, jitter, seed);
}

/* Unlike the nearest point of worley(), a spot is never clipped by a neighbouring cell: every
 * spot in reach is tested and the one covering the sample most wins. */
spot spots_uv(double u, double v, int cells, double density, double rmin, double rmax, double soft,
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
