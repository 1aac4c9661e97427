/* alien: scaled green skin, purple spots, glowing veins, cells with nuclei, a marbled core. */
#include "gentex.h"

enum { ALIEN_SCALES = 14 };

static double alien_scales_height(double u, double v)
{
    cell c = worley_uv(u, v, ALIEN_SCALES, 0.7, 91);
    double t = c.f1 / (c.f1 + c.f2);
    double dome = 1.0 - 4.0 * t * t;
    return dome * (0.8 + 0.2 * hash01(c.id, 4)) + 0.05 * fbm(u, v, 40, 2, 0.5, 92);
}

int gen_alien_scales_n(image *img) { return normal_map(img, alien_scales_height, 2.4); }

int gen_alien_skin(image *img)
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

int gen_alien_spots(image *img)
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

int gen_alien_veins(image *img)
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

int gen_alien_cells(image *img)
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

int gen_alien_core(image *img)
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
