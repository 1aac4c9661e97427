/* Light-map skirts (uv_skirt.h): thin strips that run on past every border of the light-map UV,
 * drawn by the light-map raster only.
 *
 * A texel on an island's border is half outside it: the rasterizer leaves it empty and the
 * gutter dilation copies its neighbour into it, so a bilinear read near the border blends in
 * light that is a texel off, an error linear in the texel size that shows as seams along every
 * border and rim. A skirt is the border triangle's own plane carried SKIRT_TEXELS beyond the
 * edge: every attribute (position, normal, UVs) extrapolated linearly, so the border texels
 * hold the light of the surface continued, as conservative rasterization with attribute
 * extrapolation would give, on any device. The skirts stay inside the atlas padding. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_uv.h"
#include "error.h"
#include "uv_skirt.h"

/* How far a skirt reaches past its edge, in texels of the default light map: the half texel a
 * border texel's centre can lie outside, and a bilinear read's half texel more; less than the
 * atlas padding (NACRE_ATLAS_PAD), so a skirt never reaches a neighbour. */
#define SKIRT_TEXELS 1.5
/* Extrapolating a sliver (in light-map space) amplifies its attributes' differences: past this
 * barycentric weight the skirt copies the edge's own vertices instead. */
#define BARY_MAX 4.0

static void lerp_vertex(const nacre_vertex *a, const nacre_vertex *b, const nacre_vertex *c, const double w[3],
                        nacre_vertex *o)
{
    const float *fa = (const float *)a, *fb = (const float *)b, *fc = (const float *)c;
    float *fo = (float *)o;
    for (size_t k = 0; k < sizeof *o / sizeof(float); ++k) fo[k] = (float)(w[0] * fa[k] + w[1] * fb[k] + w[2] * fc[k]);
    memcpy(o->lm_from_uv, a->lm_from_uv, sizeof o->lm_from_uv);
    o->tangent[3] = a->tangent[3];
}

/* Barycentric weights of point p in triangle (A, B, C); false for a degenerate one. */
static bool bary(const float *A, const float *B, const float *C, const double p[2], double w[3])
{
    double x1 = (double)B[0] - A[0], y1 = (double)B[1] - A[1], x2 = (double)C[0] - A[0], y2 = (double)C[1] - A[1];
    double det = x1 * y2 - x2 * y1, px = p[0] - A[0], py = p[1] - A[1];
    if (!(fabs(det) > 0)) return false;
    w[1] = (px * y2 - x2 * py) / det, w[2] = (x1 * py - px * y1) / det, w[0] = 1 - w[1] - w[2];
    return isfinite(w[0]) && isfinite(w[1]) && isfinite(w[2]);
}

nacre_result nacre_uv_skirts(nacre_mesh *m, nacre_error *err)
{
    const uint32_t tris = m->index_count / 3;
    const nacre_uv_set lm = {m->vertices[0].lm_uv, sizeof(nacre_vertex) / sizeof(float)};
    uint32_t *canon = malloc(sizeof *canon * (m->vertex_count ? m->vertex_count : 1));
    nacre_uv_edge *e = malloc(sizeof *e * 3 * (size_t)(tris ? tris : 1));
    if (!canon || !e || !nacre_uv_weld(m, lm, canon)) {
        free(canon), free(e);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory building light-map skirts", m->name);
    }
    size_t ne = 0;
    for (uint32_t t = 0; t < tris; ++t)
        for (int c = 0; nacre_uv_world_area2(m, t) > 0 && c < 3; ++c) {
            uint32_t a = canon[m->indices[3 * t + c]], b = canon[m->indices[3 * t + (c + 1) % 3]];
            if (a != b) e[ne++] = (nacre_uv_edge){a < b ? a : b, a < b ? b : a, 3 * t + (uint32_t)c};
        }
    qsort(e, ne, sizeof *e, nacre_uv_edge_cmp);
    size_t border = 0; /* edges no other triangle shares in the light-map UV: marked by lo = UINT32_MAX */
    for (size_t i = 0; i < ne;) {
        size_t j = i;
        while (j < ne && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
        if (j - i == 1) e[border++] = e[i];
        i = j;
    }
    free(canon);
    uint64_t nv = (uint64_t)m->vertex_count + 2 * border, ni = (uint64_t)m->index_count + 6 * border;
    nacre_vertex *vs = nv <= UINT32_MAX ? realloc(m->vertices, sizeof *vs * nv) : NULL;
    if (vs) m->vertices = vs;
    uint32_t *ix = vs && ni <= UINT32_MAX ? realloc(m->indices, sizeof *ix * ni) : NULL;
    if (ix) m->indices = ix;
    if (!vs || !ix) {
        free(e);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory building light-map skirts", m->name);
    }
    uint32_t v = m->vertex_count, k = m->index_count;
    const double d = SKIRT_TEXELS / 512.0;
    for (size_t i = 0; i < border; ++i) {
        uint32_t t = e[i].tri / 3, c = e[i].tri % 3;
        uint32_t ia = m->indices[3 * t + c], ib = m->indices[3 * t + (c + 1) % 3], ic = m->indices[3 * t + (c + 2) % 3];
        const nacre_vertex *a = &m->vertices[ia], *b = &m->vertices[ib], *cc = &m->vertices[ic];
        double ex = (double)b->lm_uv[0] - a->lm_uv[0], ey = (double)b->lm_uv[1] - a->lm_uv[1], len = sqrt(ex * ex + ey * ey);
        if (!(len > 0)) continue;
        ex /= len, ey /= len;
        double nx = -ey, ny = ex; /* away from the third vertex */
        if (nx * ((double)cc->lm_uv[0] - a->lm_uv[0]) + ny * ((double)cc->lm_uv[1] - a->lm_uv[1]) > 0) nx = -nx, ny = -ny;
        /* each end also runs on along the edge, so neighbouring skirts meet round convex corners */
        const double pa[2] = {a->lm_uv[0] + d * (nx - ex), a->lm_uv[1] + d * (ny - ey)},
                     pb[2] = {b->lm_uv[0] + d * (nx + ex), b->lm_uv[1] + d * (ny + ey)};
        const double *p[2] = {pa, pb};
        const nacre_vertex *own[2] = {a, b};
        for (int s = 0; s < 2; ++s) {
            double w[3];
            nacre_vertex *o = &m->vertices[v + (uint32_t)s];
            if (bary(a->lm_uv, b->lm_uv, cc->lm_uv, p[s], w) && fabs(w[0]) <= BARY_MAX && fabs(w[1]) <= BARY_MAX &&
                fabs(w[2]) <= BARY_MAX)
                lerp_vertex(a, b, cc, w, o);
            else
                *o = *own[s];
            o->lm_uv[0] = (float)p[s][0], o->lm_uv[1] = (float)p[s][1];
        }
        const uint32_t q[6] = {ia, ib, v + 1, ia, v + 1, v};
        memcpy(&m->indices[k], q, sizeof q);
        v += 2, k += 6;
    }
    free(e);
    m->vertex_count = v;
    m->lm_index_count = k;
    return NACRE_OK;
}

uint32_t nacre_mesh_skirt_vertex_count(const nacre_mesh *m)
{
    return m && m->lm_index_count > m->index_count ? (m->lm_index_count - m->index_count) / 3 : 0;
}
