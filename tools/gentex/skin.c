/* skin: epidermis (pores, freckles), dermis (capillaries), subcutis (fat lobules). */
#include "gentex.h"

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

int gen_skin_pores_n(image *img) { return normal_map(img, skin_pores_height, 1.6); }

int gen_skin_epidermis(image *img)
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

int gen_skin_dermis(image *img)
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

int gen_skin_subcutis(image *img)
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
