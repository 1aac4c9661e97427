/* phys_diff A.exr B.exr: RMS error and PSNR (peak 1) of A against B in linear RGB, over the
 * pixels both cover (alpha > 0.5) less a 2-pixel band at either's edge, for the model-change
 * measurements of docs/physics.md; and the RMS left once A is scaled by the one gain that fits B
 * best (least squares), which separates where things are from how bright they are. Prints
 * "rms R psnr P gain G rms_gain R2 px N". A tool, not part of nacre. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "io.h"

static int covered(const float *img, int w, int h, int x, int y)
{
    return x >= 0 && y >= 0 && x < w && y < h && img[4 * ((size_t)y * w + x) + 3] > 0.5f;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: phys_diff A.exr B.exr\n");
        return 2;
    }
    float *img[2] = {NULL, NULL};
    int w[2], h[2], ch;
    char err[512];
    for (int i = 0; i < 2; ++i)
        if (nacre_io_image_load_rgbaf(argv[1 + i], &img[i], &w[i], &h[i], &ch, err, sizeof err) != 0) {
            fprintf(stderr, "phys_diff: %s\n", err);
            return 1;
        }
    if (w[0] != w[1] || h[0] != h[1]) {
        fprintf(stderr, "phys_diff: sizes differ (%dx%d, %dx%d)\n", w[0], h[0], w[1], h[1]);
        return 1;
    }
    double sum = 0, ab = 0, aa = 0, bb = 0;
    size_t n = 0;
    for (int y = 0; y < h[0]; ++y)
        for (int x = 0; x < w[0]; ++x) {
            int inside = 1;
            for (int dy = -2; dy <= 2 && inside; ++dy)
                for (int dx = -2; dx <= 2; ++dx)
                    if (!covered(img[0], w[0], h[0], x + dx, y + dy) || !covered(img[1], w[0], h[0], x + dx, y + dy))
                        inside = 0;
            if (!inside) continue;
            for (int c = 0; c < 3; ++c) {
                double a = img[0][4 * ((size_t)y * w[0] + x) + c], b = img[1][4 * ((size_t)y * w[0] + x) + c];
                sum += (a - b) * (a - b), ab += a * b, aa += a * a, bb += b * b;
            }
            n++;
        }
    double rms = n ? sqrt(sum / (3.0 * n)) : NAN, g = aa > 0 ? ab / aa : 1.0;
    /* sum (g a - b)^2 = g^2 aa - 2 g ab + bb */
    double rms_g = n ? sqrt(fmax(g * g * aa - 2 * g * ab + bb, 0.0) / (3.0 * n)) : NAN;
    printf("rms %.5f psnr %.2f gain %.4f rms_gain %.5f px %zu\n", rms, rms > 0 ? -20.0 * log10(rms) : INFINITY, g, rms_g,
           n);
    free(img[0]);
    free(img[1]);
    return n ? 0 : 1;
}
