/* Images: storing pixels, and normal maps from height fields. */
#include <stdlib.h>

#include "gentex.h"

static unsigned char to_u8(double x) { return (unsigned char)floor(clamp01(x) * 255.0 + 0.5); }

void put_rgba(image *img, int x, int y, rgb c, double a)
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

int normal_map(image *img, height_fn fn, double slope)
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
