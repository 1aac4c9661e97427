/* Internal to the reference (engine/ref): the material maps (ref_tex.c). Double precision. */
#ifndef NACRE_REF_TEX_H
#define NACRE_REF_TEX_H

#include "nacre/nacre.h"

/* One kind of map (base, opacity or normal) as the GPU holds it: every file of the kind resized
 * to the largest among them, one array layer per file. Texels are decoded to linear doubles; the
 * summed-area table makes a box average over any footprint O(1). */
typedef struct ref_tex {
    int w, h, layers, channels;
    double *texels; /* layers x h x w x channels */
    double *sat;    /* layers x (h+1) x (w+1) x channels: sum of texels [0,x) x [0,y) */
} ref_tex;

typedef enum ref_kind { REF_KIND_BASE, REF_KIND_OPACITY, REF_KIND_NORMAL } ref_kind;

/* Loads the kind's files in layer order (each once), then the outer surface's map of the kind
 * (nacre_params_surface_map; the kinds are its, in order); fills index[k] (-1: layer k has
 * none) and *surface_index (-1: none). */
nacre_result ref_tex_load(ref_tex *t, ref_kind kind, const nacre_material *m, int index[NACRE_MAX_LAYERS],
                          int *surface_index, nacre_error *err);
void ref_tex_free(ref_tex *t);
/* Bilinear reconstruction at (u, v), REPEAT, like the GPU's mip-0 lookup. */
void ref_tex_bilinear(const ref_tex *t, int layer, double u, double v, double *out);
/* Mean of the bilinear reconstruction over the square of `side` texels centred at (u, v),
 * REPEAT: the converged form of a mip lookup at lod log2(side). side 0 is the bilinear value. */
void ref_tex_box(const ref_tex *t, int layer, double u, double v, double side, double *out);
/* The same under a layer's sampler modes (NACRE_SAMPLER_* bits, shaders/layers.glsl's
 * sampler_uv): each axis repeated, clamped (the edge texels continue) or mirrored, the texels
 * extended so before the mean; nearest, where the footprint is at most a texel, is the value of
 * the texel (u, v) falls in, as the GPU's magnified read. */
void ref_tex_box_mode(const ref_tex *t, int layer, uint32_t mode, double u, double v, double side, double *out);

#endif
