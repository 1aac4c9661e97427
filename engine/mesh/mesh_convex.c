/* Whether a mesh can shadow itself: not when it is convex (the sphere, the cube) or flat (the
 * plane). The renderer's shadow maps and the reference's shadow rays both follow it, so a lone
 * convex object gets neither (docs/lookdev.md). */
#include <math.h>

#include "nacre/mesh.h"

bool nacre_mesh_can_shadow_itself(const nacre_mesh *m)
{
    if (!m || m->index_count < 3) return false;
    uint64_t work = (uint64_t)(m->index_count / 3) * m->vertex_count;
    if (work > 60000000u) return true; /* too large to check: assume it may */
    double diag = 0;
    for (int k = 0; k < 3; ++k) diag += (double)(m->bounds_max[k] - m->bounds_min[k]) * (m->bounds_max[k] - m->bounds_min[k]);
    double eps = 1e-4 * sqrt(diag);
    /* Convex (and closed or flat) when every vertex lies behind every face's plane. */
    for (uint32_t t = 0; t + 2 < m->index_count; t += 3) {
        const float *a = m->vertices[m->indices[t]].position, *b = m->vertices[m->indices[t + 1]].position,
                    *c = m->vertices[m->indices[t + 2]].position;
        double u[3], v[3], n[3];
        for (int k = 0; k < 3; ++k) u[k] = (double)b[k] - a[k], v[k] = (double)c[k] - a[k];
        n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(len > 1e-30)) continue;
        for (uint32_t i = 0; i < m->vertex_count; ++i) {
            const float *p = m->vertices[i].position;
            double d = (n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2])) / len;
            if (d > eps) return true;
        }
    }
    return false;
}
