/* mesh_xform.c - a mesh's vertices under a 4x4 transform (mesh_build.h), before the mesh is
 * finished: the object placement of a scene. A transform with a negative determinant (a negative
 * scale) mirrors the mesh: the triangles' winding is swapped so front faces stay counter-
 * clockwise, the normals keep pointing out, and the tangent frames' handedness flips (as
 * gltf_model.cpp does for a glTF node). */
#include <math.h>

#include "mesh_build.h"

static void normalize_or_keep(double v[3], float out[3])
{
    double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0.0) || !isfinite(len)) return; /* finish_mesh replaces unusable vectors */
    for (int k = 0; k < 3; k++) out[k] = (float)(v[k] / len);
}

/* Returns the determinant of M's upper 3x3. */
double nacre_xform_vertex(const double M[16], float position[3], float normal[3], float tangent[4])
{
    /* The cofactor matrix (det x inverse-transpose) turns normals; its columns are cross products
     * of the columns of the upper 3x3. */
    const double *c0 = M, *c1 = M + 4, *c2 = M + 8;
    double cof[9] = {
        c1[1] * c2[2] - c1[2] * c2[1], c1[2] * c2[0] - c1[0] * c2[2], c1[0] * c2[1] - c1[1] * c2[0],
        c2[1] * c0[2] - c2[2] * c0[1], c2[2] * c0[0] - c2[0] * c0[2], c2[0] * c0[1] - c2[1] * c0[0],
        c0[1] * c1[2] - c0[2] * c1[1], c0[2] * c1[0] - c0[0] * c1[2], c0[0] * c1[1] - c0[1] * c1[0],
    };
    /* cof is det times the inverse-transpose: its sign is det's, which the normals must not take. */
    const double det = c0[0] * cof[0] + c0[1] * cof[1] + c0[2] * cof[2];
    const double sgn = det < 0.0 ? -1.0 : 1.0;
    double p[3], n[3], t[3];
    for (int r = 0; r < 3; r++) {
        p[r] = M[r] * position[0] + M[4 + r] * position[1] + M[8 + r] * position[2] + M[12 + r];
        n[r] = sgn * (cof[r] * normal[0] + cof[3 + r] * normal[1] + cof[6 + r] * normal[2]);
        t[r] = M[r] * tangent[0] + M[4 + r] * tangent[1] + M[8 + r] * tangent[2];
    }
    for (int r = 0; r < 3; r++) position[r] = (float)p[r];
    normalize_or_keep(n, normal);
    normalize_or_keep(t, tangent);
    tangent[3] *= (float)sgn; /* bitangent = w cross(n, t) follows the mirror */
    return det;
}

void nacre_mesh_apply_xform(nacre_mesh *m, const double M[16])
{
    double det = 1;
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        nacre_vertex *v = &m->vertices[i];
        det = nacre_xform_vertex(M, v->position, v->normal, v->tangent);
    }
    if (det < 0.0)
        for (uint32_t i = 0; i + 2 < m->index_count; i += 3) {
            uint32_t k = m->indices[i + 1];
            m->indices[i + 1] = m->indices[i + 2];
            m->indices[i + 2] = k;
        }
}
