/* jelly: a clear gel with specks, bubbles and strands over a pebble bed. */
#include "gentex.h"

static double jelly_surface_height(double u, double v)
{
    return fbm(u, v, 3, 4, 0.45, 141) + 0.15 * fbm(u, v, 16, 2, 0.5, 142);
}

int gen_jelly_surface_n(image *img) { return normal_map(img, jelly_surface_height, 6.0 * img->w / 256.0); }

int gen_jelly_specks(image *img)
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

int gen_jelly_bubbles(image *img)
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

int gen_jelly_strands(image *img)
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

int gen_jelly_bed(image *img)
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
