/* Internal to the reference (engine/ref): the light-map passes of light-map mode
 * (ref_lightmap.c), writing into ref_lightmaps (ref_lightmap_data.h). */
#ifndef NACRE_REF_LIGHTMAP_H
#define NACRE_REF_LIGHTMAP_H

#include <stdbool.h>
#include <stdint.h>

#include "ref_lightmap_data.h"
#include "ref_pool.h"
#include "ref_scene.h"

/* Outer light map L_0 (raster in UV space, point-sampled per texel centre, then the gutter
 * dilation), into lm->prev. */
nacre_result ref_lightmap_outer(const ref_scene *sc, ref_lightmaps *lm, int size, ref_pool *pool, nacre_error *err);
/* Marks the texels that layers 1..L-1 need: those the composite reads, then, deepest first,
 * the support of each needed texel's disc in the layer above. */
bool ref_lightmap_mark(const ref_scene *sc, ref_lightmaps *lm, ref_pool *pool, ref_counters *cnt);
/* Light map k from k-1 (lm->prev) into lm->cur at the needed texels. */
bool ref_lightmap_propagate(const ref_scene *sc, ref_lightmaps *lm, int k, ref_pool *pool, ref_counters *cnts);
/* Estimated work units of propagating layer k (for progress). */
uint64_t ref_lightmap_cost(const ref_scene *sc, const ref_lightmaps *lm, int k);

#endif
