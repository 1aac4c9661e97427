/* What `nacre render --background` puts behind the objects, on the CPU after the read-back (and
 * after the supersampled resolve, so an edge pixel blends its coverage with the background as a
 * GPU pass would): a colour, or the environment along each pixel's view ray. */
#include <math.h>
#include <string.h>

#include "error.h"
#include "nacre/image.h"
#include "nacre/util.h"

#define PI 3.14159265358979323846


/* The world point of clip-space (x, y, z, 1) through the inverse. */
static void unproject(const double inv[16], double x, double y, double z, double out[3])
{
    double p[4];
    for (int r = 0; r < 4; ++r) p[r] = inv[r] * x + inv[4 + r] * y + inv[8 + r] * z + inv[12 + r];
    for (int c = 0; c < 3; ++c) out[c] = p[c] / p[3];
}

nacre_result nacre_image_background(nacre_image *img, const nacre_background *bg, const float view_proj[16],
                                    nacre_error *err)
{
    if (!bg || bg->kind == NACRE_BACKGROUND_TRANSPARENT) return NACRE_OK;
    double inv[16];
    if (bg->kind == NACRE_BACKGROUND_ENV && (!bg->env || !bg->env->rgba))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "--background env needs an environment (--env FILE)");
    double vp[16];
    for (int i = 0; i < 16; ++i) vp[i] = view_proj[i];
    if (bg->kind == NACRE_BACKGROUND_ENV && !nacre_mat4_invert(vp, inv))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "the camera's view-projection is singular");
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            float *p = img->rgba + ((size_t)y * (size_t)img->width + (size_t)x) * 4;
            double b[3] = {bg->color[0], bg->color[1], bg->color[2]};
            if (bg->kind == NACRE_BACKGROUND_ENV) {
                /* Vulkan clip space, y down, as the renderer draws: pixel centres. */
                double nx = (x + 0.5) / img->width * 2 - 1, ny = (y + 0.5) / img->height * 2 - 1, p0[3], p1[3], d[3];
                unproject(inv, nx, ny, 0, p0);
                unproject(inv, nx, ny, 1, p1);
                double l = 0;
                for (int c = 0; c < 3; ++c) d[c] = p1[c] - p0[c], l += d[c] * d[c];
                l = sqrt(l);
                for (int c = 0; c < 3; ++c) d[c] /= l;
                nacre_env_read(bg->env, d, bg->env_rotation_deg, b);
                for (int c = 0; c < 3; ++c) b[c] = PI * bg->env_intensity * (b[c] > 0 ? b[c] : 0);
            }
            double t = 1.0 - p[3];
            for (int c = 0; c < 3; ++c) p[c] = (float)(p[c] + t * b[c]);
            p[3] = 1;
        }
    return NACRE_OK;
}
