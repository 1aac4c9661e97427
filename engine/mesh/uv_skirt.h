/* Internal: light-map skirts (uv_skirt.c), built once a mesh has its light-map UV. */
#ifndef NACRE_UV_SKIRT_H
#define NACRE_UV_SKIRT_H

#include "nacre/mesh.h"

/* Appends, for every border edge of the light-map UV, two vertices and two triangles past it
 * (indices index_count .. lm_index_count - 1; drawn by the light-map raster only) and sets
 * m->lm_index_count. Fails only when out of memory. */
nacre_result nacre_uv_skirts(nacre_mesh *m, nacre_error *err);

#endif
