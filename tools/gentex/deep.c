/* deep32: textures shared by many thin layers. */
#include "gentex.h"

int gen_deep_bands(image *img)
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

int gen_deep_dots(image *img)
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
