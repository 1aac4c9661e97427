/* The display side of an image: exposure and tone mapping (scene-referred linear light to
 * display-referred linear light in [0, 1], before the sRGB encode of nacre_image_write), and the
 * box resolve of a supersampled render. docs/lookdev.md gives the curves' sources; the curves
 * themselves are nacre/tonemap.h, which the viewer's present pass compiles as GLSL. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "nacre/image.h"
#define NACRE_TM_REAL double
#include "nacre/tonemap.h" /* the operators, shared with the viewer's GLSL */

_Static_assert(NACRE_TONEMAP_NEUTRAL == NACRE_TM_NEUTRAL && NACRE_TONEMAP_NONE == NACRE_TM_NONE &&
                   NACRE_TONEMAP_ACES == NACRE_TM_ACES && NACRE_TONEMAP_AGX == NACRE_TM_AGX,
               "nacre_tonemap numbers the operators as nacre/tonemap.h does");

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

void nacre_tonemap_rgb(nacre_tonemap op, float rgb[3])
{
    double c[3];
    for (int i = 0; i < 3; ++i) c[i] = isfinite(rgb[i]) ? fmax(rgb[i], 0.0) : (rgb[i] > 0 ? 1e30 : 0.0);
    nacre_tm_apply((int)op, c);
    for (int i = 0; i < 3; ++i) rgb[i] = (float)c[i];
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
