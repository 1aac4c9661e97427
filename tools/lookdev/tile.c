/* lookdev_tile and lookdev_env_behind: the montage of tile.h and the sky behind its images. */
#include "tile.h"

#include <stdio.h>
#include <stdlib.h>

enum { MAX_SIDE = 16384 };

static nacre_result fail(nacre_error *err, const char *msg)
{
    if (err) err->code = NACRE_ERROR_INVALID_ARGUMENT, snprintf(err->message, sizeof err->message, "%s", msg);
    return NACRE_ERROR_INVALID_ARGUMENT;
}

nacre_result lookdev_tile(const nacre_image *in, int n, int columns, int gap, const float gap_rgb[3], nacre_image *out,
                          nacre_error *err)
{
    *out = (nacre_image){0};
    if (n < 1 || columns < 1 || gap < 0) return fail(err, "tile: no image, or columns < 1, or gap < 0");
    int cw = 0, ch = 0;
    for (int i = 0; i < n; ++i) {
        if (in[i].width > cw) cw = in[i].width;
        if (in[i].height > ch) ch = in[i].height;
    }
    int cols = n < columns ? n : columns, rows = (n + columns - 1) / columns;
    long w = (long)cols * (cw + gap) + gap, h = (long)rows * (ch + gap) + gap;
    if (w > MAX_SIDE || h > MAX_SIDE) return fail(err, "tile: the montage would be over 16384 pixels a side");
    float *px = malloc((size_t)(w * h * 4) * sizeof *px);
    if (!px) {
        if (err) err->code = NACRE_ERROR_OUT_OF_MEMORY, snprintf(err->message, sizeof err->message, "tile: out of memory");
        return NACRE_ERROR_OUT_OF_MEMORY;
    }
    for (long p = 0; p < w * h; ++p) px[4 * p] = gap_rgb[0], px[4 * p + 1] = gap_rgb[1], px[4 * p + 2] = gap_rgb[2], px[4 * p + 3] = 1;
    for (int i = 0; i < n; ++i) {
        const nacre_image *im = &in[i];
        long x0 = gap + (long)(i % columns) * (cw + gap) + (cw - im->width) / 2;
        long y0 = gap + (long)(i / columns) * (ch + gap) + (ch - im->height) / 2;
        for (int y = 0; y < im->height; ++y)
            for (int x = 0; x < im->width; ++x) {
                const float *s = im->rgba + 4 * ((size_t)y * (size_t)im->width + (size_t)x);
                float *d = px + 4 * ((y0 + y) * w + x0 + x);
                for (int c = 0; c < 3; ++c) d[c] = s[c] + (1 - s[3]) * d[c];
            }
    }
    *out = (nacre_image){(int)w, (int)h, px};
    return NACRE_OK;
}

nacre_result lookdev_env_behind(nacre_image *img, const nacre_image *env, float intensity, float rotation_deg,
                                const nacre_mesh *mesh, const float view[3], nacre_error *err)
{
    nacre_camera cam = {.yaw_deg = view[0], .pitch_deg = view[1], .distance = view[2]};
    float vp[16], eye[3];
    nacre_camera_eval(&cam, mesh->bounds_min, mesh->bounds_max, img->width, img->height, vp, eye);
    nacre_background bg = {.kind = NACRE_BACKGROUND_ENV, .env = env, .env_intensity = intensity,
                           .env_rotation_deg = rotation_deg};
    return nacre_image_background(img, &bg, vp, err);
}
