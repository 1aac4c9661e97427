/* The display side of an image: exposure and tone mapping (scene-referred linear light to
 * display-referred linear light in [0, 1], before the sRGB encode of nacre_image_write), and the
 * box resolve of a supersampled render. docs/lookdev.md gives the curves' sources. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "nacre/image.h"

static const char *const NAMES[] = {"neutral", "none", "aces", "agx"};

const char *nacre_tonemap_name(nacre_tonemap op)
{
    return (unsigned)op < sizeof NAMES / sizeof NAMES[0] ? NAMES[op] : "?";
}

bool nacre_tonemap_from_name(const char *name, nacre_tonemap *out)
{
    for (int i = 0; name && i < (int)(sizeof NAMES / sizeof NAMES[0]); ++i)
        if (!strcmp(name, NAMES[i])) return *out = (nacre_tonemap)i, true;
    return false;
}

static double clamp01(double v) { return v > 0 ? (v < 1 ? v : 1) : 0; } /* NaN -> 0 */

static void mat3_apply(const double m[3][3], double c[3])
{
    double o[3];
    for (int i = 0; i < 3; ++i) o[i] = m[i][0] * c[0] + m[i][1] * c[1] + m[i][2] * c[2];
    memcpy(c, o, sizeof o);
}

/* Khronos PBR Neutral (the Khronos 3D Commerce specification, 2024): below the compression
 * start the image is the input less the offset that cancels a 4% Fresnel at normal incidence,
 * so a base colour under white light of intensity 1 comes out as authored. */
static void neutral(double c[3])
{
    const double start = 0.8 - 0.04, desaturation = 0.15;
    double x = fmin(c[0], fmin(c[1], c[2]));
    double offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    for (int i = 0; i < 3; ++i) c[i] -= offset;
    double peak = fmax(c[0], fmax(c[1], c[2]));
    if (peak < start) return;
    const double d = 1.0 - start;
    double new_peak = 1.0 - d * d / (peak + d - start);
    double g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    for (int i = 0; i < 3; ++i) c[i] = c[i] * (new_peak / peak) * (1.0 - g) + new_peak * g;
}

/* ACES: Stephen Hill's fit of the RRT + sRGB ODT (BakingLab's ACES.hlsl), sRGB linear in and out. */
static void aces(double c[3])
{
    static const double in[3][3] = {{0.59719, 0.35458, 0.04823}, {0.07600, 0.90834, 0.01566}, {0.02840, 0.13383, 0.83777}};
    static const double out[3][3] = {{1.60475, -0.53108, -0.07367}, {-0.10208, 1.10813, -0.00605}, {-0.00327, -0.07276, 1.07602}};
    mat3_apply(in, c);
    for (int i = 0; i < 3; ++i) {
        double v = c[i];
        c[i] = (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081);
    }
    mat3_apply(out, c);
}

/* AgX: Benjamin Wrensch's minimal AgX (2023), the sixth-order polynomial fit of Blender's default
 * AgX base contrast, its inset and outset matrices, and the 2.2 display EOTF it is fitted for. */
static void agx(double c[3])
{
    static const double inset[3][3] = {{0.842479062253094, 0.0784335999999992, 0.0792237451477643},
                                       {0.0423282422610123, 0.878468636469772, 0.0791661274605434},
                                       {0.0423756549057051, 0.0784336, 0.879142973793104}};
    static const double outset[3][3] = {{1.19687900512017, -0.0980208811401368, -0.0990297440797205},
                                        {-0.0528968517574562, 1.15190312990417, -0.0989611768448433},
                                        {-0.0529716355144438, -0.0980434501171241, 1.15107367264116}};
    const double min_ev = -12.47393, max_ev = 4.026069;
    mat3_apply(inset, c);
    for (int i = 0; i < 3; ++i) {
        double e = c[i] > 0 ? log2(c[i]) : min_ev; /* log2 of 0 or less: the floor */
        double x = (fmin(fmax(e, min_ev), max_ev) - min_ev) / (max_ev - min_ev);
        double x2 = x * x, x4 = x2 * x2;
        c[i] = 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x - 0.00232;
    }
    mat3_apply(outset, c);
    for (int i = 0; i < 3; ++i) c[i] = pow(fmax(c[i], 0.0), 2.2);
}

void nacre_tonemap_rgb(nacre_tonemap op, float rgb[3])
{
    double c[3];
    for (int i = 0; i < 3; ++i) c[i] = isfinite(rgb[i]) ? fmax(rgb[i], 0.0) : (rgb[i] > 0 ? 1e30 : 0.0);
    if (op == NACRE_TONEMAP_NEUTRAL) neutral(c);
    else if (op == NACRE_TONEMAP_ACES) aces(c);
    else if (op == NACRE_TONEMAP_AGX) agx(c);
    for (int i = 0; i < 3; ++i) rgb[i] = (float)clamp01(c[i]);
}

void nacre_image_tonemap(nacre_image *img, nacre_tonemap op, double exposure_ev)
{
    if (!img || !img->rgba) return;
    const double scale = exp2(exposure_ev);
    const size_t n = (size_t)img->width * (size_t)img->height;
    for (size_t i = 0; i < n; ++i) {
        float *p = img->rgba + i * 4, a = p[3];
        /* Colour is premultiplied by coverage (a resolved edge): mapped as the surface's own colour. */
        double unmul = a > 0 && a < 1 ? 1.0 / a : 1.0;
        for (int c = 0; c < 3; ++c) p[c] = (float)(p[c] * scale * unmul);
        nacre_tonemap_rgb(op, p);
        if (unmul != 1.0)
            for (int c = 0; c < 3; ++c) p[c] *= a;
    }
}

nacre_result nacre_image_box_resolve(const nacre_image *in, int factor, nacre_image *out, nacre_error *err)
{
    memset(out, 0, sizeof *out);
    if (!in || !in->rgba || factor < 1 || in->width % factor || in->height % factor)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "box resolve: %dx%d is not a multiple of %d",
                         in ? in->width : 0, in ? in->height : 0, factor);
    int w = in->width / factor, h = in->height / factor;
    float *px = malloc((size_t)w * (size_t)h * 4 * sizeof *px);
    if (!px) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory resolving a %dx%d image", w, h);
    const double norm = 1.0 / ((double)factor * factor);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double sum[4] = {0};
            for (int sy = 0; sy < factor; ++sy) {
                const float *row = in->rgba + ((size_t)(y * factor + sy) * (size_t)in->width + (size_t)x * factor) * 4;
                for (int sx = 0; sx < factor * 4; ++sx) sum[sx % 4] += row[sx];
            }
            for (int c = 0; c < 4; ++c) px[((size_t)y * (size_t)w + (size_t)x) * 4 + (size_t)c] = (float)(sum[c] * norm);
        }
    *out = (nacre_image){w, h, px};
    return NACRE_OK;
}
