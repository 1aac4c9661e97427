/* Internal to the reference (engine/ref): a surface point's frame and the light that reaches it
 * (ref_light.c), shared by the light-map passes and the shading below them. */
#ifndef NACRE_REF_LIGHT_H
#define NACRE_REF_LIGHT_H

#include "ref_scene.h"

/* The interpolated surface at a pixel's hit: uv, position, tangent frame, UV density and the
 * pixel's uv footprint. */
typedef struct ref_surface {
    double uv[2], P[3];
    double N[3], T[3], B[3];
    double density[2];
    double footprint;
    double color[3]; /* the vertex colour (nacre_vertex.color) */
} ref_surface;

/* Ambient excluded: sum over lights of colour x falloff x max(N.L, 0), clamped to 60000. */
void ref_direct_light(const ref_scene *sc, const double Nw[3], const double P[3], double out[3]);
/* common.glsl's ambient_at(): the material's ambient plus the environment's irradiance at Nw. */
void ref_ambient_at(const ref_scene *sc, const double Nw[3], double out[3]);
/* Tangent-space normal of layer k's map at uv, box-filtered over `side` normal-map texels (the
 * pixel's footprint), under the sampler modes `mode` (the layer's, as layers.glsl's
 * layer_normal; 0 for the light-map raster's read, which has none). */
void ref_layer_normal(const ref_scene *sc, int k, uint32_t mode, double u, double v, double side, double n[3]);
/* A tangent-space normal in world space, through the surface's frame. */
void ref_to_world(const ref_surface *s, const double n[3], double out[3]);

#endif
