/* Internal: the light-map atlas (uv_atlas.c), below the UV analysis (mesh_uv.c) that decides
 * when a mesh needs one. */
#ifndef NACRE_UV_ATLAS_H
#define NACRE_UV_ATLAS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "nacre/mesh.h"

/* Atlas padding around each island, per side, in light-map UV units: 2 texels of the default
 * 512-texel light map, so neighbours are 4 texels apart and every gutter texel that a bilinear
 * read of an island touches is nearer that island than any other (the dilation's rule). */
#define NACRE_ATLAS_PAD (2.0 / 512.0)
/* The texel floor: no island is placed smaller than this along either axis (3 texels of the
 * default light map), so the smallest part of a mesh still holds texel centres of its own. */
#define NACRE_ATLAS_FLOOR (3.0 / 512.0)
/* ... and, on charts of the geometry, this many texels of the default light map for each radian
 * the normals turn across the chart (uv_atlas.c, set_floors). */
#define NACRE_ATLAS_PER_RADIAN (8.0 / 512.0)

/* Twice the world area of triangle t; 0 for a sliver (mesh.c's test), which no pixel shows. */
double nacre_uv_world_area2(const nacre_mesh *m, uint32_t t);

/* Two unit axes spanning the plane perpendicular to n (any plane when n is zero). */
void nacre_uv_plane_axes(const double n[3], double axes[2][3]);

/* What an island's parameter is: its UV0, its vertices projected onto the island's mean plane
 * (metres; charts, and UV0 islands without area), or the lm_uv its vertices hold when the atlas
 * is built (TEXCOORD_1 of the primitives that have it). */
enum { NACRE_PARAM_UV0 = 0, NACRE_PARAM_PLANE = 1, NACRE_PARAM_LM = 2 };

/* uv_atlas.c: packs the islands (island[t] per triangle, how[i] each one's parameter) into the
 * unit square and fills every vertex's lm_uv, lm_density and lm_from_uv; splits vertices that two islands share.
 * false with a reason in `why` when the islands cannot be placed. */
nacre_result nacre_uv_atlas_build(nacre_mesh *m, const uint32_t *island, uint32_t island_count,
                                  const uint8_t *how, bool *placed, char *why, size_t why_len,
                                  nacre_error *err);

#endif
