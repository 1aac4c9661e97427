/* Internal: the light-map chart of every texel (uv_seams.c), for the chart-aware reads of the
 * dilation and the propagations on the GPU and in the reference (docs/technique.md, "Chart
 * seams"). */
#ifndef NACRE_UV_SEAMS_H
#define NACRE_UV_SEAMS_H

#include <stdint.h>

#include "nacre/mesh.h"

/* A texel of the chart map: the chart (1-based; 0 none) in the low 24 bits, the Chebyshev
 * distance in texels to the nearest texel of another chart (capped at 255) in the high 8. */
#define NACRE_CHART_ID(t) ((t) & 0xffffffu)
#define NACRE_CHART_FREE(t) ((t) >> 24)

/* Fills map[S * S] (row-major, v down as the light maps) for the light-map UV of m. A chart is a
 * set of light-map triangles (skirts included) joined through shared vertices or vertices at the
 * same light-map UV. A texel whose centre a triangle covers takes its chart (later triangles
 * over earlier ones, the skirts drawn first, as the GPU's raster draws them); an uncovered texel
 * within `reach` texels (Chebyshev) of covered ones takes the nearest one's chart, as the gutter
 * dilation fills it; the rest get 0. *charts (when not NULL): how many charts the UV has. Fails
 * only when out of memory. */
nacre_result nacre_lm_chart_map(const nacre_mesh *m, int S, int reach, uint32_t *map, uint32_t *charts,
                                nacre_error *err);

#endif
