/* Internal: charts grown over the surface from its geometry (uv_chart.c), for meshes whose UV0
 * cannot hold light maps; the atlas (uv_atlas.h) projects and packs them. */
#ifndef NACRE_UV_CHART_H
#define NACRE_UV_CHART_H

#include <stdbool.h>
#include <stdint.h>

#include "nacre/mesh.h"

/* chart[t] for every triangle (UINT32_MAX: no world area), numbered 0..*chart_count-1. Each
 * chart's triangles all face its area-weighted mean normal and project onto that plane without
 * overlap; with hard_edges no chart runs across an edge whose vertex normals are split (the
 * light jumps there) nor joins triangles of another curvature class. false when out of memory. */
bool nacre_uv_charts(const nacre_mesh *m, bool hard_edges, uint32_t *chart, uint32_t *chart_count);

#endif
