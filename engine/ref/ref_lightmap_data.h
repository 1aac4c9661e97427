/* Internal to the reference (engine/ref): the light maps as data (ref_lightmap_data.c): what the
 * light-map passes (ref_lightmap.c) write and the shading (ref_shade.c) reads, with the one
 * bilinear read both use. */
#ifndef NACRE_REF_LIGHTMAP_DATA_H
#define NACRE_REF_LIGHTMAP_DATA_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

typedef struct ref_lightmaps {
    int S;           /* texels per side */
    int gutter;      /* dilation reach in texels */
    uint8_t *cov;    /* coverage after dilation, 0 or 1 (the same for every layer) */
    uint32_t *chart; /* the chart map (engine/mesh/uv_seams.h): each texel's chart, reads keep the centre's */
    double *stretch; /* metres per UV (u, v) per texel; NULL when the mesh's density is uniform */
    double *prev;    /* light map k-1: rgb premultiplied by coverage */
    double *cur;     /* light map k */
    atomic_uint_least32_t *need; /* per layer, one bit per texel: read by the layers below or the composite */
    size_t words;                /* 32-bit words per layer of `need` */
} ref_lightmaps;

void ref_lightmap_free(ref_lightmaps *lm);
/* Bilinear, clamp-to-edge read of `map` (lm->prev or lm->cur): rgb and the coverage; with
 * `chart` not 0, of that chart's texels alone (the others weigh nothing: seams.glsl). */
void ref_lightmap_read(const ref_lightmaps *lm, const double *map, double u, double v, uint32_t chart, double rgb[3],
                       double *coverage);
/* The chart of the texel holding (u, v). */
uint32_t ref_lightmap_chart_at(const ref_lightmaps *lm, double u, double v);
/* The same read of lm->cur, the light map of the layer being composited. */
void ref_lightmap_sample(const ref_lightmaps *lm, double u, double v, double rgb[3], double *coverage);

#endif
