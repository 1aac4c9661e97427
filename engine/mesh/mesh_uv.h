/* Internal: UV analysis and the light-map UV of every mesh (mesh_uv.c: coverage, islands and the
 * choice of UV set), above the atlas it may build (uv_atlas.h). Used by mesh.c once normals, tangents and UV density
 * are known, and by the tests of the analysis. */
#ifndef NACRE_MESH_UV_H
#define NACRE_MESH_UV_H

#include "nacre/mesh.h"
#include "uv_atlas.h"

/* Texels per side of the grid every overlap is measured on. */
#define NACRE_UV_GRID 256
/* A UV set is unique when at most this fraction of its covered texels is covered twice: meshes
 * whose islands touch along edges that float rounding moved a little still pass. */
#define NACRE_UV_UNIQUE_MAX 0.001
/* Islands are also cut where the faces on either side of an edge turn by more than this: the
 * light changes abruptly there, and a light map that runs on across the edge blurs it. */
#define NACRE_UV_CREASE_DEG 65.0

/* A UV set: vertex i's (u, v) at base + i * stride floats. */
typedef struct nacre_uv_set {
    const float *base;
    size_t stride;
} nacre_uv_set;

static inline const float *nacre_uv_at(nacre_uv_set s, uint32_t i) { return s.base + (size_t)i * s.stride; }

/* *overlap = the fraction of the covered cells of an n x n grid over [0,1]^2 that two or more
 * triangles cover (cell centres, top-left rule, so triangles sharing an edge or a vertex never
 * both count it); 0 when nothing is covered. Stops after ~10^8 cell tests (a mesh that stacks
 * thousands of layers of UV). false when out of memory. */
bool nacre_uv_overlap(nacre_uv_set uv, const uint32_t *indices, uint32_t index_count, int n, double *overlap);

/* canon[i] = the first vertex with i's position and UV (uv with stride 0 welds by position). */
bool nacre_uv_weld(const nacre_mesh *m, nacre_uv_set uv, uint32_t *canon);

/* An edge between welded vertices lo < hi, of triangle corner `tri` (a triangle or 3t + c). */
typedef struct nacre_uv_edge {
    uint32_t lo, hi, tri;
} nacre_uv_edge;
int nacre_uv_edge_cmp(const void *a, const void *b); /* qsort order: lo, hi, tri */

/* Solves e1 = T du1 + B dv1, e2 = T du2 + B dv2 for T = dP/du and B = dP/dv; false when the UV
 * triangle is degenerate (nacre_mesh.c's test, relative to the UV extent). */
bool nacre_uv_solve(const double e1[3], const double e2[3], double du1, double dv1, double du2, double dv2,
                    double T[3], double B[3]);

/* Islands of a UV set over m's triangles: island[t] per triangle, UINT32_MAX for triangles with
 * no world area (no pixel shows them). Triangles join across edges whose two ends agree in
 * position and UV (values, not indices: files repeat vertices), whose UV orientations agree
 * (with no UV area counting as an orientation of its own) and whose faces meet at less than
 * NACRE_UV_CREASE_DEG. Fills the report's island counts;
 * degenerate[i] (may be NULL; island_count entries, caller frees) marks islands without UV area.
 * Returns false when out of memory. */
bool nacre_uv_islands(const nacre_mesh *m, nacre_uv_set uv, uint32_t *island, uint32_t *island_count,
                      bool **degenerate, nacre_uv_report *report);

/* Measures UV0 (and uv1: 2 floats per vertex, or NULL) and gives m its light-map UV, density and
 * UV0-to-light-map map (nacre/mesh.h); builds an atlas where neither set is unique, which may add
 * vertices. Fails only when out of memory: a mesh without unique light maps gets
 * NACRE_LIGHTMAP_UV_NONE and its reason. */
nacre_result nacre_mesh_lightmap_setup(nacre_mesh *m, const float *uv1, nacre_error *err);

#endif
