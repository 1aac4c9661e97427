/* Float RGBA images: reading and writing through the io island, and comparing two images. */
#include "nacre/image.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "io.h"
#include "nacre/util.h"

static bool valid_image(const nacre_image *img)
{
    return img && img->rgba && img->width > 0 && img->height > 0;
}

nacre_result nacre_image_write(const char *path, const nacre_image *img, nacre_error *err)
{
    if (!path || !*path) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "no image path given");
    if (!valid_image(img))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "%s: no image to write (%dx%d)", path,
                         img ? img->width : 0, img ? img->height : 0);
    char msg[NACRE_ERROR_MESSAGE_MAX];
    if (nacre_io_image_write_rgbaf(path, img->width, img->height, img->rgba, msg, sizeof msg) != 0)
        return NACRE_ERR(err, NACRE_ERROR_IO, "%s", msg);
    return NACRE_OK;
}

nacre_result nacre_image_read(const char *path, nacre_image *out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_image_read: out is NULL");
    memset(out, 0, sizeof *out);
    if (!path || !*path) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "no image path given");
    char msg[NACRE_ERROR_MESSAGE_MAX];
    float *px = NULL;
    int w = 0, h = 0, channels = 0, is_float = 0;
    if (nacre_io_image_load_rgbaf_ex(path, &px, &w, &h, &channels, &is_float, msg, sizeof msg) != 0)
        return NACRE_ERR(err, NACRE_ERROR_IO, "%s", msg);
    if (!is_float) {
        /* 8/16-bit files hold sRGB-encoded colour; alpha is linear coverage. */
        size_t n = (size_t)w * (size_t)h;
        for (size_t i = 0; i < n; i++)
            for (int c = 0; c < 3; c++) px[i * 4 + (size_t)c] = (float)nacre_srgb_decode(px[i * 4 + (size_t)c]);
    }
    out->width = w;
    out->height = h;
    out->rgba = px;
    return NACRE_OK;
}

void nacre_image_free(nacre_image *img)
{
    if (!img) return;
    free(img->rgba);
    img->rgba = NULL;
    img->width = img->height = 0;
}

nacre_result nacre_image_compare(const nacre_image *a, const nacre_image *b, nacre_image_diff *out,
                                 nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_image_compare: out is NULL");
    memset(out, 0, sizeof *out);
    if (!valid_image(a) || !valid_image(b))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_image_compare: missing image");
    if (a->width != b->width || a->height != b->height)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "nacre_image_compare: sizes differ (%dx%d vs %dx%d)", a->width, a->height,
                         b->width, b->height);
    const size_t n = (size_t)a->width * (size_t)a->height;
    double sum_sq = 0.0, max_abs = 0.0, sum_a[3] = {0, 0, 0}, sum_b[3] = {0, 0, 0};
    size_t fin_a[3] = {0, 0, 0}, fin_b[3] = {0, 0, 0};
    bool any_nonfinite = false;
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            double x = a->rgba[i * 4 + (size_t)c], y = b->rgba[i * 4 + (size_t)c];
            bool fx = isfinite(x), fy = isfinite(y);
            if (fx) sum_a[c] += x, fin_a[c]++;
            else out->nonfinite_a++;
            if (fy) sum_b[c] += y, fin_b[c]++;
            else out->nonfinite_b++;
            if (!fx || !fy) {
                any_nonfinite = true;
                continue;
            }
            double d = fabs(x - y);
            sum_sq += d * d;
            if (d > max_abs) max_abs = d;
        }
    /* A NaN or Inf never compares as close: the error measures become infinite, so a broken
     * render cannot pass a tolerance check. The means cover the finite values. */
    if (any_nonfinite) {
        out->rmse = INFINITY;
        out->max_abs = INFINITY;
        out->psnr_db = -INFINITY;
    } else {
        out->rmse = sqrt(sum_sq / (double)(n * 3));
        out->max_abs = max_abs;
        out->psnr_db = out->rmse == 0.0 ? INFINITY : 20.0 * log10(1.0 / out->rmse);
    }
    for (int c = 0; c < 3; c++) {
        out->mean_a[c] = fin_a[c] ? sum_a[c] / (double)fin_a[c] : 0.0;
        out->mean_b[c] = fin_b[c] ? sum_b[c] / (double)fin_b[c] : 0.0;
    }
    return NACRE_OK;
}
