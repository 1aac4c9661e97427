/* The reference's light maps as data: their lifetime and the bilinear clamp-to-edge read (the
 * GPU's sampler on the light-map array) that the propagation and the shading share. */
#include <stdlib.h>
#include <string.h>

#include "ref_lightmap_data.h"
#include "uv_seams.h"

void ref_lightmap_free(ref_lightmaps *lm)
{
    free(lm->cov);
    free(lm->chart);
    free(lm->stretch);
    free(lm->prev);
    free(lm->cur);
    free((void *)lm->need);
    memset(lm, 0, sizeof *lm);
}

void ref_lightmap_read(const ref_lightmaps *lm, const double *map, double u, double v, uint32_t chart, double rgb[3],
                       double *cov)
{
    const int S = lm->S;
    double x = u * S - 0.5, y = v * S - 0.5;
    /* Clamp to edge: beyond [-1, S] every read is the edge texel anyway (NaN reads a corner). */
    x = x >= -1 ? (x <= S ? x : S) : -1;
    y = y >= -1 ? (y <= S ? y : S) : -1;
    int fx = (int)(x + 1) - 1, fy = (int)(y + 1) - 1; /* floor, as x + 1 >= 0 */
    double ax = x - fx, ay = y - fy;
    int x0 = fx < 0 ? 0 : fx, x1 = fx + 1 > S - 1 ? S - 1 : fx + 1;
    int y0 = fy < 0 ? 0 : fy, y1 = fy + 1 > S - 1 ? S - 1 : fy + 1;
    if (x0 > S - 1) x0 = S - 1;
    if (y0 > S - 1) y0 = S - 1;
    size_t i00 = (size_t)y0 * S + x0, i10 = (size_t)y0 * S + x1, i01 = (size_t)y1 * S + x0, i11 = (size_t)y1 * S + x1;
    double w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
    if (chart && lm->chart) {
        const uint32_t *m = lm->chart;
        w00 *= NACRE_CHART_ID(m[i00]) == chart, w10 *= NACRE_CHART_ID(m[i10]) == chart;
        w01 *= NACRE_CHART_ID(m[i01]) == chart, w11 *= NACRE_CHART_ID(m[i11]) == chart;
    }
    const double *a = map + 3 * i00, *b = map + 3 * i10, *c = map + 3 * i01, *d = map + 3 * i11;
    rgb[0] = w00 * a[0] + w10 * b[0] + w01 * c[0] + w11 * d[0];
    rgb[1] = w00 * a[1] + w10 * b[1] + w01 * c[1] + w11 * d[1];
    rgb[2] = w00 * a[2] + w10 * b[2] + w01 * c[2] + w11 * d[2];
    *cov = w00 * lm->cov[i00] + w10 * lm->cov[i10] + w01 * lm->cov[i01] + w11 * lm->cov[i11];
}

void ref_lightmap_sample(const ref_lightmaps *lm, double u, double v, double rgb[3], double *coverage)
{
    ref_lightmap_read(lm, lm->cur, u, v, 0, rgb, coverage);
}

uint32_t ref_lightmap_chart_at(const ref_lightmaps *lm, double u, double v)
{
    if (!lm->chart) return 0;
    const int S = lm->S;
    double x = u * S, y = v * S;
    int i = x >= 0 ? (x < S ? (int)x : S - 1) : 0, j = y >= 0 ? (y < S ? (int)y : S - 1) : 0;
    return NACRE_CHART_ID(lm->chart[(size_t)j * S + i]);
}
