/* mesh_uvgen.c - UV0 for the triangles of primitives that had no TEXCOORD_0 (mesh_build.h).
 *
 * glTF leaves UVs optional (CAD and engine exports often have none), and a constant layer needs
 * none, but the layers' parallax and the light-map atlas need a UV0 with area. Until the light-map
 * charts (mesh_uv.c) can serve as UV0, each such triangle is projected onto the axis plane its
 * face normal points at most (a box projection, as a triplanar look-dev mapping does): one metre
 * is the same UV length everywhere, so a texture keeps its scale and the UV density is uniform; each
 * of the six faces reads unmirrored from outside (v down), so tangents keep w = +1. A vertex shared
 * by triangles of two faces is split. Opposite faces and parts stacked along an axis share UV0
 * texels; the light-map atlas cuts them apart as it does for any reused UV0. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "mesh_build.h"

/* Right and up of each face (+X, -X, +Y, -Y, +Z, -Z): cross(right, up) is the face's normal. */
static const float FACE[6][2][3] = {
    {{0, 0, -1}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 0}},  {{1, 0, 0}, {0, 0, -1}},
    {{1, 0, 0}, {0, 0, 1}},  {{1, 0, 0}, {0, 1, 0}}, {{-1, 0, 0}, {0, 1, 0}},
};

static int face_of(const nacre_mesh *m, const uint32_t *ix)
{
    const float *a = m->vertices[ix[0]].position, *b = m->vertices[ix[1]].position, *c = m->vertices[ix[2]].position;
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) e1[k] = (double)b[k] - a[k], e2[k] = (double)c[k] - a[k];
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    int axis = fabs(n[0]) >= fabs(n[1]) && fabs(n[0]) >= fabs(n[2]) ? 0 : fabs(n[1]) >= fabs(n[2]) ? 1 : 2;
    return axis * 2 + (n[axis] < 0.0);
}

nacre_result nacre_mesh_project_uv0(nacre_mesh *m, const uint8_t *missing, float **uv1, const char *label,
                                    nacre_error *err)
{
    const uint32_t nv = m->vertex_count, nt = m->index_count / 3;
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++)
            if (missing[i]) lo[k] = fminf(lo[k], m->vertices[i].position[k]), hi[k] = fmaxf(hi[k], m->vertices[i].position[k]);
    /* One UV unit per largest extent of the UV-less part: its UV0 spans about [0, 1]. */
    double extent = 0.0;
    for (int k = 0; k < 3; k++) extent = fmax(extent, (double)hi[k] - lo[k]);
    if (!(extent > 0.0) || !isfinite(extent)) return NACRE_OK; /* no area: finish_mesh refuses it */

    /* slot[v * 6 + face]: the vertex standing for v on that face; v itself serves its first face. */
    uint32_t *slot = malloc(sizeof *slot * 6 * (size_t)nv);
    uint32_t extra = 0;
    if (!slot) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label);
    memset(slot, 0xff, sizeof *slot * 6 * (size_t)nv);
    int8_t *first = malloc(nv ? nv : 1);
    if (!first) {
        free(slot);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label);
    }
    memset(first, -1, nv);
    for (uint32_t t = 0; t < nt; t++) {
        const uint32_t *ix = &m->indices[t * 3];
        if (!missing[ix[0]]) continue; /* a primitive has UV0 on all its corners or on none */
        const int f = face_of(m, ix);
        for (int j = 0; j < 3; j++) {
            const uint32_t v = ix[j];
            if (first[v] < 0) first[v] = (int8_t)f, slot[(size_t)v * 6 + (size_t)f] = v;
            else if (slot[(size_t)v * 6 + (size_t)f] == UINT32_MAX) slot[(size_t)v * 6 + (size_t)f] = nv + extra++;
        }
    }
    if ((uint64_t)nv + extra > UINT32_MAX) {
        free(slot), free(first);
        return NACRE_ERR(err, NACRE_ERROR_MESH, "%s: too many vertices after splitting the UV faces", label);
    }
    if (extra) {
        nacre_vertex *vs = realloc(m->vertices, sizeof *vs * ((size_t)nv + extra));
        if (!vs) {
            free(slot), free(first);
            return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label);
        }
        m->vertices = vs;
        m->vertex_count = nv + extra;
        float *u1 = *uv1 ? realloc(*uv1, sizeof *u1 * 2 * ((size_t)nv + extra)) : NULL;
        if (*uv1 && !u1) {
            free(slot), free(first);
            return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label);
        }
        if (u1) *uv1 = u1;
    }
    for (uint32_t v = 0; v < nv; v++)
        for (int f = 0; f < 6; f++) {
            const uint32_t s = slot[(size_t)v * 6 + (size_t)f];
            if (s == UINT32_MAX) continue;
            nacre_vertex *d = &m->vertices[s];
            if (s != v) {
                *d = m->vertices[v];
                if (*uv1) (*uv1)[(size_t)s * 2] = (*uv1)[(size_t)v * 2], (*uv1)[(size_t)s * 2 + 1] = (*uv1)[(size_t)v * 2 + 1];
            }
            double u = 0.0, w = 0.0;
            for (int k = 0; k < 3; k++) {
                const double p = (double)d->position[k] - lo[k];
                u += p * FACE[f][0][k], w += p * FACE[f][1][k];
            }
            d->uv[0] = (float)(u / extent);
            d->uv[1] = (float)(-w / extent); /* v runs down the image */
        }
    for (uint32_t t = 0; t < nt; t++) {
        uint32_t *ix = &m->indices[t * 3];
        if (!missing[ix[0]]) continue;
        const int f = face_of(m, ix);
        for (int j = 0; j < 3; j++) ix[j] = slot[(size_t)ix[j] * 6 + (size_t)f];
    }
    free(slot), free(first);
    m->uv0_generated = true;
    return NACRE_OK;
}
