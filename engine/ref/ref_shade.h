/* Internal to the reference (engine/ref): compositing the layers into a pixel (ref_shade.c),
 * after ref_pixel.h has cast its ray. */
#ifndef NACRE_REF_SHADE_H
#define NACRE_REF_SHADE_H

#include "ref_lightmap_data.h"
#include "ref_pixel.h"
#include "ref_scene.h"

/* Composites layer k (after ref_pixel_enter); lm is the light map of layer k (NULL outside
 * light-map mode or for k = 0). */
void ref_shade_layer(const ref_scene *sc, ref_pixel *px, int k, const ref_lightmaps *lm, ref_counters *cnt);
/* pi D V F of glTF's metallic-roughness highlight (shaders/pbr.glsl's ggx_term), per channel:
 * GGX, height-correlated Smith, Schlick from F0, for alpha = roughness^2 (not clamped here). */
void ref_ggx_term(double nl, double nv, double nh, double vh, double alpha, const double F0[3], double out[3]);
/* Adds the specular term and writes rgba (0 where the ray missed). */
void ref_shade_finish(const ref_scene *sc, const ref_pixel *px, float rgba[4]);

#endif
