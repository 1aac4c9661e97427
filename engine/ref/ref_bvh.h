/* Internal to the reference (engine/ref): ray casting against the mesh (ref_bvh.c). */
#ifndef NACRE_REF_BVH_H
#define NACRE_REF_BVH_H

#include <stdint.h>

#include "nacre/nacre.h"

typedef struct ref_bvh_node {
    double lo[3], hi[3];
    int32_t first; /* leaf: first index into tris; inner: left child (right = first + 1) */
    int32_t count; /* > 0: leaf */
} ref_bvh_node;

typedef struct ref_bvh {
    const nacre_mesh *mesh;
    ref_bvh_node *nodes;
    uint32_t *tris;
    int node_count;
} ref_bvh;

nacre_result ref_bvh_build(ref_bvh *b, const nacre_mesh *mesh, nacre_error *err);
void ref_bvh_free(ref_bvh *b);
/* Closest front-facing (counter-clockwise seen from the ray's origin) triangle hit by o + t d,
 * t in [0, 1]; equal depths go to the lower triangle index, like a LESS depth test in draw
 * order. Returns the triangle or -1, with t and the barycentrics of its vertices 1 and 2. */
int64_t ref_bvh_hit(const ref_bvh *b, const double o[3], const double d[3], double *t, double *b1, double *b2);

#endif
