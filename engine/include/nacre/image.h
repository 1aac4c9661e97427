/* nacre/image.h - float RGBA images in linear light, read and written through OpenImageIO.
 *
 * Writing goes to a temporary file beside the target, then renames it over the target, so a
 * failed write never leaves a half-written or clobbered file. PNG/JPEG/TIFF are written as 8-bit
 * sRGB, EXR as half-float linear. Reading converts sRGB-encoded 8/16-bit files to linear.
 */
#ifndef NACRE_IMAGE_H
#define NACRE_IMAGE_H

#include <stdbool.h>
#include <stddef.h>

#include "nacre/limits.h"
#include "nacre/result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct nacre_image {
    int width, height;
    float *rgba; /* width*height*4 floats, linear, row 0 at the top */
} nacre_image;

typedef struct nacre_image_diff {
    double rmse;         /* over RGB, linear */
    double max_abs;      /* largest per-channel difference, linear */
    double psnr_db;      /* 20 log10(1 / rmse); INFINITY when identical */
    double mean_a[3], mean_b[3];
    size_t nonfinite_a, nonfinite_b; /* NaN/Inf channel counts */
} nacre_image_diff;

nacre_result nacre_image_write(const char *path, const nacre_image *img, nacre_error *err);
nacre_result nacre_image_read(const char *path, nacre_image *out, nacre_error *err);
void nacre_image_free(nacre_image *img);
/* Both images must have the same size; else NACRE_ERROR_INVALID_ARGUMENT. */
nacre_result nacre_image_compare(const nacre_image *a, const nacre_image *b, nacre_image_diff *out,
                                 nacre_error *err);

/* Display transforms (docs/lookdev.md): the tone-mapped image is display-referred linear light
 * in [0, 1], which nacre_image_write then encodes as sRGB for PNG. Zero is the default. */
typedef enum nacre_tonemap {
    NACRE_TONEMAP_NEUTRAL = 0, /* Khronos PBR Neutral: authored colours as authored, highlights rolled off */
    NACRE_TONEMAP_NONE = 1,    /* clipped to [0, 1] */
    NACRE_TONEMAP_ACES = 2,    /* Stephen Hill's fit of ACES RRT + sRGB ODT */
    NACRE_TONEMAP_AGX = 3      /* Wrensch's polynomial fit of Blender's default AgX */
} nacre_tonemap;
const char *nacre_tonemap_name(nacre_tonemap op); /* "neutral", "none", "aces", "agx" */
bool nacre_tonemap_from_name(const char *name, nacre_tonemap *out);
/* One linear RGB colour (exposure already applied) through the curve, into [0, 1]. */
void nacre_tonemap_rgb(nacre_tonemap op, float rgb[3]);
/* The whole image in place: colour times 2^exposure_ev, then the curve; alpha unchanged (colour
 * at partial coverage is taken as premultiplied). */
void nacre_image_tonemap(nacre_image *img, nacre_tonemap op, double exposure_ev);
/* The mean of each factor x factor block (a supersampled render's resolve); both sides of `in`
 * must be multiples of factor. Free `out` with nacre_image_free. */
nacre_result nacre_image_box_resolve(const nacre_image *in, int factor, nacre_image *out, nacre_error *err);

/* Environment light (docs/lookdev.md): an equirectangular image of radiance (linear rgb, row 0 up)
 * as the 9 spherical-harmonic coefficients of its irradiance, with each band's cosine convolution
 * and basis constant folded in. intensity scales the radiance; rotation turns it about +Y (a
 * feature at yaw Y appears at Y + rotation). A uniform radiance L gives irradiance pi L. */
nacre_result nacre_env_irradiance_sh(const nacre_image *env, double intensity, double rotation_deg,
                                     float sh[NACRE_ENV_SH][3], nacre_error *err);
/* The irradiance the coefficients give at unit normal n (world space), floored at 0. */
void nacre_env_irradiance(const float sh[NACRE_ENV_SH][3], const double n[3], double out[3]);
/* The world direction of equirectangular coordinates (u, v) in [0, 1] (v down from the top):
 * yaw (0.5 - u) x 360 + rotation, pitch (0.5 - v) x 180, degrees (nacre_light_direction's). */
void nacre_env_direction(double u, double v, double rotation_deg, double d[3]);

/* The environment's specular part (docs/lookdev.md, "Environment specular"): its radiance
 * prefiltered on the CPU by GGX lobes, one level per roughness (level i of NACRE_ENV_LEVELS:
 * roughness i / (NACRE_ENV_LEVELS - 1), (NACRE_ENV_WIDTH >> i) x (NACRE_ENV_WIDTH / 2 >> i)
 * texels, rgba, alpha 1), in the image's own orientation and radiance: rotation and intensity are
 * applied where it is read. `id` is unique per map made, so a renderer uploads each once. */
typedef struct nacre_env_specular {
    unsigned long long id;
    int width, height, levels; /* level 0 */
    float *rgba[NACRE_ENV_LEVELS];
} nacre_env_specular;
nacre_result nacre_env_specular_make(const nacre_image *env, nacre_env_specular *out, nacre_error *err);
void nacre_env_specular_free(nacre_env_specular *s);
/* The prefiltered radiance towards world direction d (unit) at mip level `lod` (roughness x
 * (NACRE_ENV_LEVELS - 1)), read as a GPU sampler reads the map (bilinear, u repeating, v
 * clamped, linear between levels) with the map turned by rotation_deg about +Y. */
void nacre_env_specular_read(const nacre_env_specular *s, const double d[3], double rotation_deg, double lod,
                             double out[3]);
/* The image itself (not prefiltered) towards world direction d, turned by rotation_deg: bilinear,
 * u repeating, v clamped. */
void nacre_env_read(const nacre_image *env, const double d[3], double rotation_deg, double out[3]);

/* What `nacre render --background` puts behind the objects (docs/lookdev.md). Zero: transparent. */
typedef enum nacre_background_kind {
    NACRE_BACKGROUND_TRANSPARENT = 0, /* alpha stays coverage, colour premultiplied by it */
    NACRE_BACKGROUND_COLOR = 1,       /* linear rgb, tone-mapped with the objects */
    NACRE_BACKGROUND_ENV = 2          /* the environment seen through each pixel, in nacre's units */
} nacre_background_kind;
typedef struct nacre_background {
    nacre_background_kind kind;
    float color[3];
    const nacre_image *env;       /* ENV: the equirectangular image, its intensity and rotation */
    float env_intensity, env_rotation_deg;
} nacre_background;
/* The image (linear, alpha coverage, colour premultiplied) over the background: rgb += (1 - a)
 * background, a = 1, unless transparent. view_proj: the camera's for the image's size
 * (nacre_camera_eval). The environment shows pi x intensity x its pixels: nacre's units, in which
 * a sky of radiance L lights a white surface with pi L (a Cycles world of strength pi). */
nacre_result nacre_image_background(nacre_image *img, const nacre_background *bg, const float view_proj[16],
                                    nacre_error *err);

/* The split-sum table (NACRE_ENV_DFG^2 texels, rgba, row-major, N.V along x, roughness along y,
 * texel centres at (i + 0.5) / NACRE_ENV_DFG): r, g the GGX albedo's scale and bias of F0 (height-
 * correlated Smith, Schlick's Fresnel), b Blinn-Phong's lobe integral for power 2 / alpha^2 - 2
 * times (power + 1) / (8 pi), a 1. The same numbers every call (a fixed point set). */
void nacre_env_dfg_table(float *rgba);
/* The table at (nv, roughness), read as a GPU sampler reads it (bilinear, clamped). */
void nacre_env_dfg_read(const float *table, double nv, double roughness, double out[3]);

#ifdef __cplusplus
}
#endif
#endif
