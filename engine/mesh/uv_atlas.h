/* Internal: the light-map atlas (uv_atlas.c), below the UV analysis (mesh_uv.c) that decides
 * when a mesh needs one. */
#ifndef NACRE_UV_ATLAS_H
#define NACRE_UV_ATLAS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "nacre/mesh.h"

/* Atlas padding around each island, per side, in light-map UV units: 4 texels of the default
 * 512-texel light map, so neighbours are 8 texels apart, the reach of the gutter dilation. */
#define NACRE_ATLAS_PAD (4.0 / 512.0)

/* Twice the world area of triangle t; 0 for a sliver (mesh.c's test), which no pixel shows. */
double nacre_uv_world_area2(const nacre_mesh *m, uint32_t t);

/* uv_atlas.c: repacks the islands of UV0 (island per triangle as above) into the unit square and
 * fills every vertex's lm_uv, lm_density and lm_from_uv; splits vertices that two islands share.
 * false with a reason in `why` when the islands cannot be placed. */
nacre_result nacre_uv_atlas_build(nacre_mesh *m, const uint32_t *island, uint32_t island_count,
                                  const bool *degenerate, bool *placed, char *why, size_t why_len,
                                  nacre_error *err);

#endif
