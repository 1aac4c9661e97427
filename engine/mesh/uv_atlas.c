/* The light-map atlas (nacre/mesh.h): UV0's islands placed side by side in the unit square.
 *
 * Each island keeps its orientation and is scaled by s_i = sqrt(world area / UV area), so texels
 * cover the same world area everywhere, times one factor g for the whole mesh: the largest g at
 * which a shelf packer (islands by height, left to right, row after row) still fits them all,
 * found by bisection. Every island is padded by NACRE_ATLAS_PAD on each side for the gutter
 * dilation and the blur. Islands without UV area are projected onto their own plane instead, in
 * metres, so they still get texels of their own (and no parallax offset in the light map). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "uv_atlas.h"

double nacre_uv_world_area2(const nacre_mesh *m, uint32_t t)
{
    const float *p0 = m->vertices[m->indices[3 * t]].position, *p1 = m->vertices[m->indices[3 * t + 1]].position,
                *p2 = m->vertices[m->indices[3 * t + 2]].position;
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) e1[k] = (double)p1[k] - p0[k], e2[k] = (double)p2[k] - p0[k];
    double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double a2 = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double ref = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2] + e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
    return a2 > 1e-12 * ref ? a2 : 0.0;
}

typedef struct island_box {
    double lo[2], hi[2];  /* bounds of the island's parameter: UV0, or metres in its plane */
    double world, param;  /* areas: world (m^2) and parameter */
    double scale;         /* light-map units per parameter unit, before the global factor */
    double axes[2][3];    /* islands without UV area: the plane they are projected onto */
    double at[2];         /* lower corner of its place in the atlas, padding included */
    double tilt[2][2];    /* projected islands: range of the vertex normals' tilt along each axis */
    double floor[2];      /* least extent along each axis in light-map units (texel floor) */
} island_box;

typedef struct corner {
    uint32_t vertex, island, index; /* index: the vertex's slot for this island */
} corner;

static int cmp_corner(const void *pa, const void *pb)
{
    const corner *a = pa, *b = pb;
    if (a->vertex != b->vertex) return a->vertex < b->vertex ? -1 : 1;
    return a->island < b->island ? -1 : a->island > b->island;
}

/* Gives every (vertex, island) pair its own vertex: the first island keeps the vertex, others
 * get copies appended. vertex_island[v] is the island of v afterwards (UINT32_MAX: none). */
static bool split_vertices(nacre_mesh *m, const uint32_t *island, uint32_t **vertex_island)
{
    const uint32_t tris = m->index_count / 3;
    corner *c = malloc(sizeof *c * 3 * (size_t)(tris ? tris : 1));
    if (!c) return false;
    size_t n = 0;
    for (uint32_t t = 0; t < tris; ++t)
        for (int k = 0; island[t] != UINT32_MAX && k < 3; ++k) c[n++] = (corner){m->indices[3 * t + k], island[t], 0};
    qsort(c, n, sizeof *c, cmp_corner);
    size_t u = 0, extra = 0;
    for (size_t i = 0; i < n; ++i) {
        if (u > 0 && c[u - 1].vertex == c[i].vertex && c[u - 1].island == c[i].island) continue;
        extra += u > 0 && c[u - 1].vertex == c[i].vertex;
        c[u++] = c[i];
    }
    if ((uint64_t)m->vertex_count + extra > UINT32_MAX) {
        free(c);
        return false;
    }
    const uint32_t nv = m->vertex_count + (uint32_t)extra;
    nacre_vertex *vs = realloc(m->vertices, sizeof *vs * nv);
    uint32_t *vi = malloc(sizeof *vi * nv);
    if (vs) m->vertices = vs;
    if (!vs || !vi) {
        free(c), free(vi);
        return false;
    }
    for (uint32_t i = 0; i < nv; ++i) vi[i] = UINT32_MAX;
    uint32_t next = m->vertex_count;
    for (size_t i = 0; i < u; ++i) {
        bool first = i == 0 || c[i - 1].vertex != c[i].vertex;
        c[i].index = first ? c[i].vertex : next++;
        if (!first) m->vertices[c[i].index] = m->vertices[c[i].vertex];
        vi[c[i].index] = c[i].island;
    }
    for (uint32_t t = 0; t < tris; ++t)
        for (int k = 0; island[t] != UINT32_MAX && k < 3; ++k) {
            corner key = {m->indices[3 * t + k], island[t], 0};
            const corner *hit = bsearch(&key, c, u, sizeof *c, cmp_corner);
            m->indices[3 * t + k] = hit->index;
        }
    m->vertex_count = nv;
    free(c);
    *vertex_island = vi;
    return true;
}

static void param_of(const nacre_vertex *v, const island_box *b, uint8_t how, double out[2])
{
    if (how != NACRE_PARAM_PLANE) {
        const float *q = how == NACRE_PARAM_LM ? v->lm_uv : v->uv;
        out[0] = q[0], out[1] = q[1];
        return;
    }
    for (int a = 0; a < 2; ++a)
        out[a] = b->axes[a][0] * v->position[0] + b->axes[a][1] * v->position[1] + b->axes[a][2] * v->position[2];
}

void nacre_uv_plane_axes(const double n_in[3], double axes[2][3])
{
    double n[3] = {n_in[0], n_in[1], n_in[2]}, len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0) || !isfinite(len)) n[0] = 0, n[1] = 0, n[2] = 1, len = 1;
    for (int k = 0; k < 3; ++k) n[k] /= len;
    double ref[3] = {fabs(n[0]) < 0.9 ? 1.0 : 0.0, fabs(n[0]) < 0.9 ? 0.0 : 1.0, 0};
    double d = ref[0] * n[0] + ref[1] * n[1] + ref[2] * n[2], *t = axes[0], *b = axes[1];
    for (int k = 0; k < 3; ++k) t[k] = ref[k] - d * n[k];
    double tl = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    for (int k = 0; k < 3; ++k) t[k] /= tl;
    b[0] = n[1] * t[2] - n[2] * t[1], b[1] = n[2] * t[0] - n[0] * t[2], b[2] = n[0] * t[1] - n[1] * t[0];
}

/* Bounds and areas of every island; how[i] says what its parameter is (uv_atlas.h). */
static void measure_islands(const nacre_mesh *m, const uint32_t *island, const uint8_t *how, island_box *b, uint32_t n)
{
#define flat_(i) (how[i] == NACRE_PARAM_PLANE)
    const uint32_t tris = m->index_count / 3;
    double (*normal)[3] = calloc(n ? n : 1, sizeof *normal);
    for (uint32_t t = 0; normal && t < tris; ++t) {
        if (island[t] == UINT32_MAX || !flat_(island[t])) continue;
        const float *p0 = m->vertices[m->indices[3 * t]].position, *p1 = m->vertices[m->indices[3 * t + 1]].position,
                    *p2 = m->vertices[m->indices[3 * t + 2]].position;
        double e1[3], e2[3], *s = normal[island[t]];
        for (int k = 0; k < 3; ++k) e1[k] = (double)p1[k] - p0[k], e2[k] = (double)p2[k] - p0[k];
        s[0] += e1[1] * e2[2] - e1[2] * e2[1], s[1] += e1[2] * e2[0] - e1[0] * e2[2], s[2] += e1[0] * e2[1] - e1[1] * e2[0];
    }
    for (uint32_t i = 0; i < n; ++i) {
        b[i] = (island_box){.lo = {INFINITY, INFINITY}, .hi = {-INFINITY, -INFINITY}, .tilt = {{1, -1}, {1, -1}}};
        if (flat_(i)) nacre_uv_plane_axes(normal ? normal[i] : (double[3]){0, 0, 1}, b[i].axes);
    }
    free(normal);
    /* A projected island turns in its plane to its principal axes, the long one along u: a
     * diagonal strip (a rim, a cable) then fills its box, and the shelves stay low. */
    double (*mom)[6] = calloc(n ? n : 1, sizeof *mom); /* w, x, y, xx, xy, yy */
    for (uint32_t t = 0; mom && t < tris; ++t) {
        if (island[t] == UINT32_MAX || !flat_(island[t])) continue;
        double w = nacre_uv_world_area2(m, t), *q = mom[island[t]];
        for (int k = 0; k < 3; ++k) {
            double p[2];
            param_of(&m->vertices[m->indices[3 * t + k]], &b[island[t]], true, p);
            q[0] += w, q[1] += w * p[0], q[2] += w * p[1], q[3] += w * p[0] * p[0], q[4] += w * p[0] * p[1],
                q[5] += w * p[1] * p[1];
        }
    }
    for (uint32_t i = 0; mom && i < n; ++i) {
        const double *q = mom[i];
        if (!flat_(i) || !(q[0] > 0)) continue;
        double mx = q[1] / q[0], my = q[2] / q[0];
        double cxx = q[3] / q[0] - mx * mx, cxy = q[4] / q[0] - mx * my, cyy = q[5] / q[0] - my * my;
        double phi = 0.5 * atan2(2 * cxy, cxx - cyy), c = cos(phi), sn = sin(phi), ax[2][3];
        for (int k = 0; k < 3; ++k)
            ax[0][k] = c * b[i].axes[0][k] + sn * b[i].axes[1][k], ax[1][k] = -sn * b[i].axes[0][k] + c * b[i].axes[1][k];
        memcpy(b[i].axes, ax, sizeof ax);
    }
    free(mom);
    for (uint32_t t = 0; t < tris; ++t) {
        if (island[t] == UINT32_MAX) continue;
        island_box *x = &b[island[t]];
        double q[3][2];
        for (int k = 0; k < 3; ++k) {
            param_of(&m->vertices[m->indices[3 * t + k]], x, how[island[t]], q[k]);
            for (int a = 0; a < 2; ++a) x->lo[a] = fmin(x->lo[a], q[k][a]), x->hi[a] = fmax(x->hi[a], q[k][a]);
        }
        for (int k = 0; flat_(island[t]) && k < 3; ++k) {
            const float *nv = m->vertices[m->indices[3 * t + k]].normal;
            for (int a = 0; a < 2; ++a) {
                double d = x->axes[a][0] * nv[0] + x->axes[a][1] * nv[1] + x->axes[a][2] * nv[2];
                x->tilt[a][0] = fmin(x->tilt[a][0], d), x->tilt[a][1] = fmax(x->tilt[a][1], d);
            }
        }
        x->param += 0.5 * fabs((q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[2][0] - q[0][0]) * (q[1][1] - q[0][1]));
        x->world += 0.5 * nacre_uv_world_area2(m, t);
    }
    for (uint32_t i = 0; i < n; ++i) b[i].scale = b[i].param > 0 && b[i].world > 0 ? sqrt(b[i].world / b[i].param) : 0;
#undef flat_
}

/* The texel floor of every island at `k` (1 in full): NACRE_ATLAS_FLOOR, and on a projected island
 * NACRE_ATLAS_PER_RADIAN texels for each radian its normals turn along the axis. The light is
 * interpolated between texels, with an error that grows as (texel x curvature)^2: a bevel or a
 * cable a few texels round needs more of them than its area gives. */
static void set_floors(island_box *b, uint32_t n, const uint8_t *how, double k)
{
    for (uint32_t i = 0; i < n; ++i)
        for (int a = 0; a < 2; ++a) {
            double turn = how[i] == NACRE_PARAM_PLANE && b[i].tilt[a][1] >= b[i].tilt[a][0]
                              ? asin(fmin(1.0, b[i].tilt[a][1])) - asin(fmax(-1.0, b[i].tilt[a][0])) : 0.0;
            b[i].floor[a] = fmax(NACRE_ATLAS_FLOOR, k * turn * NACRE_ATLAS_PER_RADIAN);
        }
}

/* Shelf packing at global factor g: true when every island fits in the unit square; with
 * `place`, records where each goes. order: islands by padded height, tallest first. */
static bool shelf(island_box *b, const uint32_t *order, uint32_t n, double g, bool place)
{
    const double pad2 = 2 * NACRE_ATLAS_PAD;
    double x = 0, y = 0, row = 0;
    for (uint32_t k = 0; k < n; ++k) {
        island_box *i = &b[order[k]];
        double w = fmax(g * i->scale * (i->hi[0] - i->lo[0]), i->floor[0]) + pad2,
               h = fmax(g * i->scale * (i->hi[1] - i->lo[1]), i->floor[1]) + pad2;
        if (!(w <= 1 && h <= 1)) return false;
        if (x + w > 1) y += row, x = 0, row = 0;
        if (y + h > 1) return false;
        if (place) i->at[0] = x, i->at[1] = y;
        x += w;
        row = fmax(row, h);
    }
    return true;
}

typedef struct by_height {
    double h;
    uint32_t island;
} by_height;

static int cmp_height(const void *pa, const void *pb)
{
    const by_height *a = pa, *b = pb;
    if (a->h != b->h) return a->h > b->h ? -1 : 1;
    return a->island < b->island ? -1 : a->island > b->island;
}

nacre_result nacre_uv_atlas_build(nacre_mesh *m, const uint32_t *island, uint32_t n, const uint8_t *how,
                                  bool *placed, char *why, size_t why_len, nacre_error *err)
{
    *placed = false;
    island_box *b = calloc(n ? n : 1, sizeof *b);
    uint32_t *order = malloc(sizeof *order * (n ? n : 1)), *vertex_island = NULL;
    if (!b || !order || !split_vertices(m, island, &vertex_island)) {
        free(b), free(order);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory building the light-map atlas", m->name);
    }
    measure_islands(m, island, how, b, n);
    by_height *sorted = malloc(sizeof *sorted * (n ? n : 1));
    if (!sorted) {
        free(b), free(order), free(vertex_island);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory building the light-map atlas", m->name);
    }
    for (uint32_t i = 0; i < n; ++i) sorted[i] = (by_height){b[i].scale * (b[i].hi[1] - b[i].lo[1]), i};
    qsort(sorted, n, sizeof *sorted, cmp_height);
    for (uint32_t i = 0; i < n; ++i) order[i] = sorted[i].island;
    free(sorted);

    double lo = 0, hi = INFINITY;
    for (uint32_t i = 0; i < n; ++i) {
        double ext = b[i].scale * fmax(b[i].hi[0] - b[i].lo[0], b[i].hi[1] - b[i].lo[1]);
        if (ext > 0) hi = fmin(hi, (1 - 2 * NACRE_ATLAS_PAD) / ext);
    }
    /* the curvature floors give way (halving) before the islands fail to fit */
    double fk = 1;
    set_floors(b, n, how, fk);
    while (n > 0 && fk > 1.0 / 64 && !shelf(b, order, n, 0, false)) set_floors(b, n, how, fk *= 0.5);
    if (n > 0 && !shelf(b, order, n, 0, false)) set_floors(b, n, how, fk = 0);
    if (n == 0 || !shelf(b, order, n, 0, false)) {
        snprintf(why, why_len,
                 "its %u separate pieces do not fit one light map, even at the least size of %g texels and %g of "
                 "padding each at 512 texels: a mesh of that many disconnected or folded parts needs a TEXCOORD_1",
                 n, NACRE_ATLAS_FLOOR * 512, NACRE_ATLAS_PAD * 512);
    } else {
        if (!isfinite(hi)) hi = 1;
        if (shelf(b, order, n, hi, false)) lo = hi;
        for (int it = 0; it < 60 && lo < hi; ++it) {
            double mid = 0.5 * (lo + hi);
            if (shelf(b, order, n, mid, false)) lo = mid;
            else hi = mid;
        }
        shelf(b, order, n, lo, true);
        *placed = true;
    }
    for (uint32_t v = 0; v < m->vertex_count; ++v) {
        nacre_vertex *x = &m->vertices[v];
        uint32_t i = vertex_island[v];
        double s = i != UINT32_MAX ? lo * b[i].scale : 0, sa[2] = {s, s};
        double q[2] = {0, 0};
        if (i != UINT32_MAX) param_of(x, &b[i], how[i], q); /* before lm_uv is overwritten */
        memset(x->lm_from_uv, 0, sizeof x->lm_from_uv);
        memcpy(x->lm_density, x->uv_density, sizeof x->lm_density);
        x->lm_uv[0] = x->lm_uv[1] = 0;
        if (!*placed || i == UINT32_MAX || !(s > 0)) continue;
        for (int a = 0; a < 2; ++a) {
            /* the texel floor stretches an island too small for it along that axis */
            double ext = b[i].hi[a] - b[i].lo[a];
            if (ext > 0 && s * ext < b[i].floor[a]) sa[a] = b[i].floor[a] / ext;
            x->lm_uv[a] = (float)((q[a] - b[i].lo[a]) * sa[a] + b[i].at[a] + NACRE_ATLAS_PAD);
            /* metres per light-map unit: UV0's density over the island's scale, or the plane's */
            x->lm_density[a] = (float)(how[i] != NACRE_PARAM_UV0 ? 1.0 / sa[a] : x->uv_density[a] / sa[a]);
        }
        if (how[i] == NACRE_PARAM_UV0) x->lm_from_uv[0] = (float)sa[0], x->lm_from_uv[3] = (float)sa[1];
    }
    free(b), free(order), free(vertex_island);
    return NACRE_OK;
}
