/* An equirectangular environment's diffuse light as 9 spherical-harmonic coefficients of
 * irradiance (Ramamoorthi and Hanrahan 2001), computed once on the CPU when it is loaded.
 * Convention (docs/lookdev.md): the pixel at (u, v), u across from the left, v down from the top,
 * is the direction nacre_light_direction gives for yaw (0.5 - u) x 360 + rotation and pitch
 * (0.5 - v) x 180, so a bright spot at yaw and pitch lights the side `--light YAW,PITCH` would,
 * and the image is seen from inside unmirrored (as Blender's world shows it). */
#include <math.h>
#include <string.h>

#include "error.h"
#include "nacre/image.h"

#define PI 3.14159265358979323846

/* The 9 real SH basis functions at unit d, with their constants. */
static void basis(const double d[3], double y[9])
{
    double x = d[0], yy = d[1], z = d[2];
    y[0] = 0.282095;
    y[1] = 0.488603 * yy, y[2] = 0.488603 * z, y[3] = 0.488603 * x;
    y[4] = 1.092548 * x * yy, y[5] = 1.092548 * yy * z, y[6] = 0.315392 * (3 * z * z - 1);
    y[7] = 1.092548 * x * z, y[8] = 0.546274 * (x * x - yy * yy);
}

void nacre_env_direction(double u, double v, double rotation_deg, double d[3])
{
    double yaw = ((0.5 - u) * 360.0 + rotation_deg) * PI / 180.0, pitch = (0.5 - v) * PI;
    d[0] = cos(pitch) * sin(yaw), d[1] = sin(pitch), d[2] = cos(pitch) * cos(yaw);
}

nacre_result nacre_env_irradiance_sh(const nacre_image *env, double intensity, double rotation_deg,
                                     float sh[NACRE_ENV_SH][3], nacre_error *err)
{
    memset(sh, 0, sizeof(float) * NACRE_ENV_SH * 3);
    if (!env || !env->rgba || env->width < 2 || env->height < 1)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "environment: no image (%dx%d)", env ? env->width : 0,
                         env ? env->height : 0);
    if (!(intensity >= 0) || !isfinite(intensity) || !isfinite(rotation_deg))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "environment: intensity %g, rotation %g", intensity, rotation_deg);
    double acc[NACRE_ENV_SH][3] = {{0}};
    const int w = env->width, h = env->height;
    const double dphi = 2 * PI / w, dtheta = PI / h;
    for (int j = 0; j < h; ++j) {
        double v = (j + 0.5) / h;
        double domega = dphi * dtheta * cos((0.5 - v) * PI); /* the row's solid angle per pixel */
        for (int i = 0; i < w; ++i) {
            const float *p = env->rgba + ((size_t)j * (size_t)w + (size_t)i) * 4;
            double L[3];
            for (int c = 0; c < 3; ++c) {
                if (!isfinite(p[c]))
                    return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                                     "environment: pixel (%d, %d) holds %g, not a radiance", i, j, (double)p[c]);
                L[c] = p[c] > 0 ? p[c] : 0; /* real HDRIs hold tiny negatives from their compression */
            }
            double d[3], y[9];
            nacre_env_direction((i + 0.5) / w, v, rotation_deg, d);
            basis(d, y);
            for (int k = 0; k < NACRE_ENV_SH; ++k)
                for (int c = 0; c < 3; ++c) acc[k][c] += L[c] * y[k] * domega;
        }
    }
    /* Irradiance: each band convolved with the clamped cosine (pi, 2 pi / 3, pi / 4), and the
     * basis constants folded in, so E(n) is the plain polynomial nacre_env_irradiance evaluates. */
    static const double band[NACRE_ENV_SH] = {PI, 2 * PI / 3, 2 * PI / 3, 2 * PI / 3, PI / 4, PI / 4, PI / 4, PI / 4, PI / 4};
    static const double konst[NACRE_ENV_SH] = {0.282095, 0.488603, 0.488603, 0.488603, 1.092548,
                                               1.092548, 0.315392, 1.092548, 0.546274};
    for (int k = 0; k < NACRE_ENV_SH; ++k)
        for (int c = 0; c < 3; ++c) sh[k][c] = (float)(acc[k][c] * band[k] * konst[k] * intensity);
    return NACRE_OK;
}

void nacre_env_irradiance(const float sh[NACRE_ENV_SH][3], const double n[3], double out[3])
{
    double x = n[0], y = n[1], z = n[2];
    const double t[NACRE_ENV_SH] = {1, y, z, x, x * y, y * z, 3 * z * z - 1, x * z, x * x - y * y};
    for (int c = 0; c < 3; ++c) {
        double e = 0;
        for (int k = 0; k < NACRE_ENV_SH; ++k) e += sh[k][c] * t[k];
        out[c] = e > 0 ? e : 0; /* the 9 terms ring below zero opposite a bright spot */
    }
}
