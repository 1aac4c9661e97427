/* UV analysis and the choice of each mesh's light-map UV (nacre/mesh.h): texel coverage on a
 * grid, islands, and TEXCOORD_1 / UV0 / atlas in that order of preference. */
#include "mesh_uv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "uv_chart.h"
#include "uv_skirt.h"

/* ---- coverage ---- */

/* Of the directions d and -d exactly one owns the points on an edge along it, so where two
 * triangles share an edge (or a fan shares its apex) one of them counts the texel centres on it. */
static bool owns_edge(double dx, double dy) { return dy > 0 || (dy == 0 && dx < 0); }

/* Cell tests one measurement may make: a mesh stacking ~2000 unit squares of UV has shown how
 * shared its texels are long before, and hostile files must not stall a load. */
#define RASTER_BUDGET (1ull << 27)

/* Adds one (saturating) to every cell whose centre the triangle (grid units) covers; *work counts
 * the cells tested. The edge functions are exact in double for float inputs scaled by a power of
 * two, so the rule holds. */
static void raster_triangle(uint8_t *cnt, int n, double ax, double ay, double bx, double by, double cx, double cy,
                            uint64_t *work)
{
    double area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
    if (!(area != 0.0) || !isfinite(area)) return;
    if (area < 0) { /* make it counter-clockwise: the interior is where all edge functions are > 0 */
        double tx = bx, ty = by;
        bx = cx, by = cy, cx = tx, cy = ty;
    }
    double x0 = ceil(fmin(ax, fmin(bx, cx)) - 0.5), x1 = floor(fmax(ax, fmax(bx, cx)) - 0.5);
    double y0 = ceil(fmin(ay, fmin(by, cy)) - 0.5), y1 = floor(fmax(ay, fmax(by, cy)) - 0.5);
    x0 = fmax(x0, 0.0), y0 = fmax(y0, 0.0), x1 = fmin(x1, n - 1.0), y1 = fmin(y1, n - 1.0);
    if (x0 > x1 || y0 > y1) return;
    *work += (uint64_t)(x1 - x0 + 1) * (uint64_t)(y1 - y0 + 1);
    const bool o0 = owns_edge(bx - ax, by - ay), o1 = owns_edge(cx - bx, cy - by), o2 = owns_edge(ax - cx, ay - cy);
    for (int y = (int)y0; y <= (int)y1; ++y) {
        double py = y + 0.5;
        for (int x = (int)x0; x <= (int)x1; ++x) {
            double px = x + 0.5;
            double e0 = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
            double e1 = (cx - bx) * (py - by) - (cy - by) * (px - bx);
            double e2 = (ax - cx) * (py - cy) - (ay - cy) * (px - cx);
            if ((e0 > 0 || (e0 == 0 && o0)) && (e1 > 0 || (e1 == 0 && o1)) && (e2 > 0 || (e2 == 0 && o2))) {
                uint8_t *c = &cnt[(size_t)y * (size_t)n + (size_t)x];
                if (*c < 255) (*c)++;
            }
        }
    }
}

bool nacre_uv_overlap(nacre_uv_set uv, const uint32_t *indices, uint32_t index_count, int n, double *overlap)
{
    *overlap = 0;
    uint8_t *cnt = calloc((size_t)n * (size_t)n, 1);
    if (!cnt) return false;
    uint64_t work = 0;
    for (uint32_t i = 0; i + 2 < index_count && work < RASTER_BUDGET; i += 3) {
        const float *a = nacre_uv_at(uv, indices[i]), *b = nacre_uv_at(uv, indices[i + 1]),
                    *c = nacre_uv_at(uv, indices[i + 2]);
        raster_triangle(cnt, n, (double)a[0] * n, (double)a[1] * n, (double)b[0] * n, (double)b[1] * n,
                        (double)c[0] * n, (double)c[1] * n, &work);
    }
    size_t covered = 0, shared = 0;
    for (size_t i = 0; i < (size_t)n * (size_t)n; ++i) covered += cnt[i] > 0, shared += cnt[i] > 1;
    free(cnt);
    *overlap = covered ? (double)shared / (double)covered : 0.0;
    return true;
}

/* ---- triangles ---- */

bool nacre_uv_solve(const double e1[3], const double e2[3], double du1, double dv1, double du2, double dv2,
                    double T[3], double B[3])
{
    double det = du1 * dv2 - du2 * dv1;
    if (!(fabs(det) > 1e-12 * (fabs(du1) + fabs(du2)) * (fabs(dv1) + fabs(dv2)))) return false;
    for (int k = 0; k < 3; k++) {
        T[k] = (e1[k] * dv2 - e2[k] * dv1) / det;
        B[k] = (e2[k] * du1 - e1[k] * du2) / det;
    }
    return true;
}

/* Unit face normal of triangle t (zero for a sliver). */
static void face_normal(const nacre_mesh *m, uint32_t t, float n[3])
{
    const float *p0 = m->vertices[m->indices[3 * t]].position, *p1 = m->vertices[m->indices[3 * t + 1]].position,
                *p2 = m->vertices[m->indices[3 * t + 2]].position;
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) e1[k] = (double)p1[k] - p0[k], e2[k] = (double)p2[k] - p0[k];
    double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    for (int k = 0; k < 3; k++) n[k] = l > 0 ? (float)(c[k] / l) : 0.0f;
}

/* UV orientation of triangle t: +1, -1, or 0 without UV area. */
static int uv_orientation(const nacre_mesh *m, nacre_uv_set uv, uint32_t t)
{
    const float *a = nacre_uv_at(uv, m->indices[3 * t]), *b = nacre_uv_at(uv, m->indices[3 * t + 1]),
                *c = nacre_uv_at(uv, m->indices[3 * t + 2]);
    double du1 = (double)b[0] - a[0], dv1 = (double)b[1] - a[1], du2 = (double)c[0] - a[0], dv2 = (double)c[1] - a[1];
    double det = du1 * dv2 - du2 * dv1;
    if (!(fabs(det) > 1e-12 * (fabs(du1) + fabs(du2)) * (fabs(dv1) + fabs(dv2)))) return 0;
    return det > 0 ? 1 : -1;
}

/* ---- islands ---- */

static uint32_t hash_floats(const float *f, int n)
{
    uint32_t h = 2166136261u;
    for (int i = 0; i < n; ++i) {
        float x = f[i] + 0.0f; /* -0 and +0 are the same coordinate */
        uint32_t b;
        memcpy(&b, &x, 4);
        h = (h ^ b) * 16777619u;
        h ^= h >> 15;
    }
    return h;
}

static bool same_vertex(const nacre_mesh *m, nacre_uv_set uv, uint32_t a, uint32_t b)
{
    const float *pa = m->vertices[a].position, *pb = m->vertices[b].position;
    const float *ua = nacre_uv_at(uv, a), *ub = nacre_uv_at(uv, b);
    return pa[0] == pb[0] && pa[1] == pb[1] && pa[2] == pb[2] && ua[0] == ub[0] && ua[1] == ub[1];
}

bool nacre_uv_weld(const nacre_mesh *m, nacre_uv_set uv, uint32_t *canon)
{
    size_t cap = 16;
    while (cap < 2 * (size_t)m->vertex_count) cap *= 2;
    uint32_t *table = malloc(cap * sizeof *table);
    if (!table) return false;
    memset(table, 0xff, cap * sizeof *table);
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        float key[5];
        memcpy(key, m->vertices[i].position, 3 * sizeof(float));
        memcpy(key + 3, nacre_uv_at(uv, i), 2 * sizeof(float));
        size_t h = hash_floats(key, 5) & (cap - 1);
        while (table[h] != UINT32_MAX && !same_vertex(m, uv, table[h], i)) h = (h + 1) & (cap - 1);
        if (table[h] == UINT32_MAX) table[h] = i;
        canon[i] = table[h];
    }
    free(table);
    return true;
}

static uint32_t find_root(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

static void unite(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = find_root(parent, a), b = find_root(parent, b);
    if (a != b) parent[a > b ? a : b] = a < b ? a : b; /* the lower triangle leads: islands keep file order */
}

int nacre_uv_edge_cmp(const void *pa, const void *pb)
{
    const nacre_uv_edge *a = pa, *b = pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return a->tri < b->tri ? -1 : a->tri > b->tri;
}

bool nacre_uv_islands(const nacre_mesh *m, nacre_uv_set uv, uint32_t *island, uint32_t *island_count,
                      bool **degenerate, nacre_uv_report *report)
{
    const uint32_t tris = m->index_count / 3;
    uint32_t *canon = malloc(sizeof *canon * (m->vertex_count ? m->vertex_count : 1));
    uint32_t *parent = malloc(sizeof *parent * (tris ? tris : 1));
    int8_t *orient = malloc(tris ? tris : 1);
    float (*normal)[3] = malloc(sizeof *normal * (tris ? tris : 1));
    nacre_uv_edge *edges = malloc(sizeof *edges * 3 * (size_t)(tris ? tris : 1));
    bool ok = canon && parent && orient && normal && edges && nacre_uv_weld(m, uv, canon);
    size_t ne = 0;
    for (uint32_t t = 0; ok && t < tris; ++t) {
        parent[t] = t;
        bool visible = nacre_uv_world_area2(m, t) > 0;
        orient[t] = visible ? (int8_t)uv_orientation(m, uv, t) : 2; /* 2: not part of any island */
        face_normal(m, t, normal[t]);
        for (int c = 0; visible && c < 3; ++c) {
            uint32_t a = canon[m->indices[3 * t + c]], b = canon[m->indices[3 * t + (c + 1) % 3]];
            if (a != b) edges[ne++] = (nacre_uv_edge){a < b ? a : b, a < b ? b : a, t};
        }
    }
    if (ok) qsort(edges, ne, sizeof *edges, nacre_uv_edge_cmp);
    const float crease = (float)cos(NACRE_UV_CREASE_DEG * 3.14159265358979323846 / 180.0);
    for (size_t i = 0; ok && i < ne;) {
        size_t j = i;
        while (j < ne && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
        for (size_t b = i + 1; b < j; ++b) /* usually two triangles: each joins the first match */
            for (size_t a = i; a < b; ++a) {
                uint32_t ta = edges[a].tri, tb = edges[b].tri;
                const float *na = normal[ta], *nb = normal[tb];
                if (orient[ta] == orient[tb] && na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2] >= crease) {
                    unite(parent, ta, tb);
                    break;
                }
            }
        i = j;
    }
    uint32_t n = 0;
    bool *deg = NULL;
    if (ok) {
        /* Islands numbered by their first triangle: a root is its island's lowest triangle. */
        for (uint32_t t = 0; t < tris; ++t) {
            if (orient[t] == 2) {
                island[t] = UINT32_MAX;
                continue;
            }
            uint32_t r = find_root(parent, t);
            island[t] = r == t ? n++ : island[r];
        }
        deg = calloc(n ? n : 1, sizeof *deg);
        ok = deg != NULL;
    }
    if (ok) {
        bool *outside = calloc(n ? n : 1, sizeof *outside);
        ok = outside != NULL;
        *report = (nacre_uv_report){.present = true, .islands = n};
        for (uint32_t t = 0; ok && t < tris; ++t) {
            if (island[t] == UINT32_MAX) continue;
            deg[island[t]] = orient[t] == 0;
            for (int c = 0; c < 3; ++c) {
                const float *q = nacre_uv_at(uv, m->indices[3 * t + c]);
                if (q[0] < -1e-6f || q[0] > 1 + 1e-6f || q[1] < -1e-6f || q[1] > 1 + 1e-6f) outside[island[t]] = true;
            }
        }
        for (uint32_t i = 0; ok && i < n; ++i) report->degenerate_islands += deg[i], report->outside_islands += outside[i];
        free(outside);
    }
    free(canon), free(parent), free(orient), free(normal), free(edges);
    if (ok && degenerate) *degenerate = deg;
    else free(deg);
    *island_count = n;
    return ok;
}

/* ---- the choice ---- */

/* Measures one UV set: islands (into island[]) and overlap. */
static bool measure(const nacre_mesh *m, nacre_uv_set uv, uint32_t *island, uint32_t *count, bool **degenerate,
                    double *degenerate_area, nacre_uv_report *report)
{
    double overlap;
    if (!nacre_uv_islands(m, uv, island, count, degenerate, report)) return false;
    if (!nacre_uv_overlap(uv, m->indices, m->index_count, NACRE_UV_GRID, &overlap)) return false;
    report->overlap = (float)overlap;
    double total = 0, deg = 0;
    for (uint32_t t = 0; t < m->index_count / 3; ++t) {
        double a = nacre_uv_world_area2(m, t);
        total += a;
        if (island[t] != UINT32_MAX && (*degenerate)[island[t]]) deg += a;
    }
    *degenerate_area = total > 0 ? deg / total : 0;
    return true;
}

static bool unique(const nacre_uv_report *r, double degenerate_area)
{
    return r->overlap <= NACRE_UV_UNIQUE_MAX && r->outside_islands == 0 && degenerate_area <= NACRE_UV_UNIQUE_MAX;
}

/* From each vertex's lm_uv: the area-weighted metres per light-map unit and the mean of the
 * triangles' Jacobians d(lm)/d(uv0), for any light-map UV (TEXCOORD_1, charts). */
static bool lm_frames(nacre_mesh *m)
{
    const nacre_vertex *vs = m->vertices;
    typedef struct { double w, dens[2], wj, J[4]; } acc;
    acc *a = calloc(m->vertex_count, sizeof *a);
    if (!a) return false;
    double total = 0, sum[2] = {0, 0};
    for (uint32_t t = 0; t < m->index_count / 3; ++t) {
        const uint32_t *ix = &m->indices[3 * t];
        const nacre_vertex *v0 = &m->vertices[ix[0]], *v1 = &m->vertices[ix[1]], *v2 = &m->vertices[ix[2]];
        double A = 0.5 * nacre_uv_world_area2(m, t);
        if (!(A > 0)) continue;
        double e1[3], e2[3], T[3], B[3];
        for (int k = 0; k < 3; k++) e1[k] = (double)v1->position[k] - v0->position[k], e2[k] = (double)v2->position[k] - v0->position[k];
        const float *q0 = vs[ix[0]].lm_uv, *q1 = vs[ix[1]].lm_uv, *q2 = vs[ix[2]].lm_uv;
        double s1 = (double)q1[0] - q0[0], t1 = (double)q1[1] - q0[1], s2 = (double)q2[0] - q0[0], t2 = (double)q2[1] - q0[1];
        if (!nacre_uv_solve(e1, e2, s1, t1, s2, t2, T, B)) continue;
        double lu = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]), lv = sqrt(B[0] * B[0] + B[1] * B[1] + B[2] * B[2]);
        if (!isfinite(lu) || !isfinite(lv)) continue;
        /* J = [uv1 edges] [uv0 edges]^-1, where UV0 has area */
        double a1 = (double)v1->uv[0] - v0->uv[0], b1 = (double)v1->uv[1] - v0->uv[1];
        double a2 = (double)v2->uv[0] - v0->uv[0], b2 = (double)v2->uv[1] - v0->uv[1];
        double det0 = a1 * b2 - a2 * b1;
        bool jac = fabs(det0) > 1e-12 * (fabs(a1) + fabs(a2)) * (fabs(b1) + fabs(b2));
        double J[4] = {0, 0, 0, 0}; /* column-major */
        if (jac) {
            J[0] = (s1 * b2 - s2 * b1) / det0, J[2] = (s2 * a1 - s1 * a2) / det0;
            J[1] = (t1 * b2 - t2 * b1) / det0, J[3] = (t2 * a1 - t1 * a2) / det0;
        }
        total += A, sum[0] += A * lu, sum[1] += A * lv;
        for (int c = 0; c < 3; ++c) {
            acc *x = &a[ix[c]];
            x->w += A, x->dens[0] += A * lu, x->dens[1] += A * lv;
            if (jac)
                for (int k = 0; k < 4; ++k) x->J[k] += A * J[k];
            x->wj += jac ? A : 0;
        }
    }
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        nacre_vertex *v = &m->vertices[i];
        for (int k = 0; k < 2; ++k)
            v->lm_density[k] = (float)fmin(a[i].w > 0 ? a[i].dens[k] / a[i].w : total > 0 ? sum[k] / total : 1.0, 3e38);
        for (int k = 0; k < 4; ++k) v->lm_from_uv[k] = a[i].wj > 0 ? (float)(a[i].J[k] / a[i].wj) : 0.0f;
    }
    free(a);
    return true;
}

static void use_uv0(nacre_mesh *m)
{
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        nacre_vertex *v = &m->vertices[i];
        memcpy(v->lm_uv, v->uv, sizeof v->lm_uv);
        memcpy(v->lm_density, v->uv_density, sizeof v->lm_density);
        v->lm_from_uv[0] = 1, v->lm_from_uv[1] = 0, v->lm_from_uv[2] = 0, v->lm_from_uv[3] = 1;
    }
}

/* UV0 as it is, when unique, keeps the layer maps' and the light maps' texels in step (no
 * atlas, no Jacobian). Past a few dozen islands it is a texture layout (cut for painting, packed
 * edge to edge, its density following the texture's detail): charts of the geometry light it
 * better. */
#define UV0_ISLANDS_MAX 16
static bool uv0_serves(const nacre_uv_report *r) { return r->islands <= UV0_ISLANDS_MAX; }

/* The triangles with TEXCOORD_1 become piece 0, kept as their file lays them out (lm_uv holds
 * it for the atlas, NACRE_PARAM_LM), the charts of the others follow, renumbered from 1. */
static bool keep_uv1(nacre_mesh *m, const float *uv1, uint32_t *chart, uint32_t *count)
{
    const uint32_t tris = m->index_count / 3;
    uint32_t *renum = malloc(sizeof *renum * (*count ? *count : 1)), n = 1;
    if (!renum) return false;
    for (uint32_t c = 0; c < *count; ++c) renum[c] = UINT32_MAX;
    for (uint32_t t = 0; t < tris; ++t) {
        if (chart[t] == UINT32_MAX) continue;
        bool with = true;
        for (int c = 0; c < 3; ++c) with = with && isfinite(uv1[2 * (size_t)m->indices[3 * t + c]]);
        if (with) {
            chart[t] = 0;
            continue;
        }
        if (renum[chart[t]] == UINT32_MAX) renum[chart[t]] = n++;
        chart[t] = renum[chart[t]];
    }
    free(renum);
    for (uint32_t i = 0; i < m->vertex_count; ++i)
        if (isfinite(uv1[2 * (size_t)i])) memcpy(m->vertices[i].lm_uv, uv1 + 2 * (size_t)i, 2 * sizeof(float));
    *count = n;
    return true;
}

/* The atlas: UV0's islands packed apart where there are few and they place uniquely, else
 * charts grown from the geometry; refused only where neither places (a mesh of more pieces
 * than one light map holds). */
static nacre_result build_atlas(nacre_mesh *m, const uint32_t *island, uint32_t n0, const bool *deg0,
                                const float *uv1_part, nacre_error *err)
{
    const uint32_t tris = m->index_count / 3;
    char why[sizeof m->lightmap_problem] = "";
    bool placed = false;
    double overlap = 0;
    nacre_result r = NACRE_OK;
    if (n0 <= UV0_ISLANDS_MAX && !uv1_part) {
        /* the atlas splits vertices: try it on a copy, keep it only where it holds */
        nacre_vertex *saved = malloc(sizeof *saved * m->vertex_count);
        uint32_t *saved_ix = malloc(sizeof *saved_ix * (m->index_count ? m->index_count : 1)), saved_n = m->vertex_count;
        if (!saved || !saved_ix) {
            free(saved), free(saved_ix);
            return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory building the light-map atlas", m->name);
        }
        memcpy(saved, m->vertices, sizeof *saved * m->vertex_count);
        memcpy(saved_ix, m->indices, sizeof *saved_ix * m->index_count);
        uint8_t *how0 = malloc(n0 ? n0 : 1);
        for (uint32_t i = 0; how0 && i < n0; ++i) how0[i] = deg0[i] ? NACRE_PARAM_PLANE : NACRE_PARAM_UV0;
        r = how0 ? nacre_uv_atlas_build(m, island, n0, how0, &placed, why, sizeof why, err)
                 : NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", m->name);
        free(how0);
        const nacre_uv_set lm1 = {m->vertices[0].lm_uv, sizeof(nacre_vertex) / sizeof(float)};
        if (r == NACRE_OK && placed && !nacre_uv_overlap(lm1, m->indices, m->index_count, NACRE_UV_GRID, &overlap))
            r = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory measuring the atlas", m->name);
        if (r == NACRE_OK && placed && overlap <= NACRE_UV_UNIQUE_MAX) {
            free(saved), free(saved_ix);
            m->lightmap_overlap = (float)overlap;
            m->lightmap_uv = NACRE_LIGHTMAP_UV_ATLAS;
            return lm_frames(m) ? NACRE_OK : NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", m->name);
        }
        nacre_vertex *cur = realloc(m->vertices, sizeof *cur * saved_n);
        if (cur) m->vertices = cur;
        memcpy(m->vertices, saved, sizeof *saved * saved_n);
        memcpy(m->indices, saved_ix, sizeof *saved_ix * m->index_count);
        m->vertex_count = saved_n;
        free(saved), free(saved_ix);
        if (r != NACRE_OK) return r;
    }
    /* Charts stop at hard edges, where the light jumps; a mesh whose every edge is hard (flat
     * shading of a dense model) would be one chart a triangle, more than a light map holds: its
     * charts run across them instead, blending one texel at each. */
    placed = false;
    for (int pass = 0; pass < 2 && !placed && r == NACRE_OK; ++pass) {
        uint32_t *chart = malloc(sizeof *chart * (tris ? tris : 1)), nc = 0;
        uint8_t *how = NULL;
        if (!chart || !nacre_uv_charts(m, pass == 0, chart, &nc) || (uv1_part && !keep_uv1(m, uv1_part, chart, &nc)) ||
            !(how = malloc(nc ? nc : 1))) {
            free(chart);
            return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory charting the mesh", m->name);
        }
        memset(how, NACRE_PARAM_PLANE, nc ? nc : 1);
        if (uv1_part) how[0] = NACRE_PARAM_LM;
        overlap = 0, why[0] = 0;
        r = nacre_uv_atlas_build(m, chart, nc, how, &placed, why, sizeof why, err);
        free(chart), free(how);
    }
    const nacre_uv_set lm2 = {m->vertices[0].lm_uv, sizeof(nacre_vertex) / sizeof(float)};
    if (r == NACRE_OK && placed && !nacre_uv_overlap(lm2, m->indices, m->index_count, NACRE_UV_GRID, &overlap))
        r = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory measuring the charts", m->name);
    if (r != NACRE_OK) return r;
    m->lightmap_overlap = (float)overlap;
    m->lightmap_uv = placed ? NACRE_LIGHTMAP_UV_CHARTS : NACRE_LIGHTMAP_UV_NONE;
    if (!placed) {
        snprintf(m->lightmap_problem, sizeof m->lightmap_problem, "%s", why);
        return NACRE_OK;
    }
    return lm_frames(m) ? NACRE_OK : NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", m->name);
}

nacre_result nacre_mesh_lightmap_setup(nacre_mesh *m, const float *uv1, nacre_error *err)
{
    const uint32_t tris = m->index_count / 3;
    const nacre_uv_set s0 = {m->vertices[0].uv, sizeof(nacre_vertex) / sizeof(float)};
    uint32_t *island = malloc(sizeof *island * (tris ? tris : 1)), n0 = 0;
    bool *deg0 = NULL, *deg1 = NULL;
    double deg_area0 = 0, deg_area1 = 0;
    nacre_result r = NACRE_OK;
    m->lightmap_problem[0] = 0;
    m->lm_index_count = 0;
    m->uv1_report = (nacre_uv_report){0};
    bool ok = island && measure(m, s0, island, &n0, &deg0, &deg_area0, &m->uv0_report);
    /* TEXCOORD_1 on some primitives only (NaN on the others' vertices): measured on the
     * triangles that have it; where unique there, the atlas keeps it and charts the rest */
    uint32_t *with1 = NULL, n_with1 = 0;
    if (ok && uv1) {
        with1 = malloc(sizeof *with1 * 3 * (size_t)(tris ? tris : 1));
        ok = with1 != NULL;
        for (uint32_t t = 0; ok && t < tris; ++t) {
            bool all = true;
            for (int c = 0; c < 3; ++c) all = all && isfinite(uv1[2 * (size_t)m->indices[3 * t + c]]);
            if (all) memcpy(&with1[3 * (size_t)n_with1++], &m->indices[3 * t], 3 * sizeof *with1);
        }
        nacre_mesh view = *m;
        view.indices = with1, view.index_count = 3 * n_with1;
        uint32_t *island1 = malloc(sizeof *island1 * (n_with1 ? n_with1 : 1)), n1;
        ok = ok && island1 && measure(&view, (nacre_uv_set){uv1, 2}, island1, &n1, &deg1, &deg_area1, &m->uv1_report);
        m->uv1_report.triangles = n_with1;
        free(island1);
    }
    m->uv0_report.triangles = tris;
    const bool uv1_unique = uv1 && ok && n_with1 > 0 && unique(&m->uv1_report, deg_area1);
    if (!ok) {
        r = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory measuring the UVs", m->name);
    } else if (uv1_unique && n_with1 == tris) {
        m->lightmap_uv = NACRE_LIGHTMAP_UV_UV1;
        m->lightmap_overlap = m->uv1_report.overlap;
        for (uint32_t i = 0; i < m->vertex_count; ++i) memcpy(m->vertices[i].lm_uv, uv1 + 2 * (size_t)i, 2 * sizeof(float));
        if (!lm_frames(m)) r = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", m->name);
    } else if (unique(&m->uv0_report, deg_area0) && uv0_serves(&m->uv0_report)) {
        m->lightmap_uv = NACRE_LIGHTMAP_UV_UV0;
        m->lightmap_overlap = m->uv0_report.overlap;
        use_uv0(m);
    } else {
        r = build_atlas(m, island, n0, deg0, uv1_unique ? uv1 : NULL, err);
    }
    free(island), free(deg0), free(deg1), free(with1);
    /* UV0 as it is keeps its borders as they were (the goldens' light maps); every UV set made
     * for the light maps, or given for them, gets skirts */
    if (r == NACRE_OK && m->lightmap_uv != NACRE_LIGHTMAP_UV_UV0 && m->lightmap_uv != NACRE_LIGHTMAP_UV_NONE)
        r = nacre_uv_skirts(m, err);
    return r;
}

/* ---- report ---- */

const char *nacre_lightmap_uv_name(nacre_lightmap_uv uv)
{
    static const char *const names[] = {"uv0", "uv1", "atlas", "charts", "none"};
    return (unsigned)uv < sizeof names / sizeof names[0] ? names[uv] : "?";
}

static int report_line(char *buf, size_t len, const char *set, const nacre_uv_report *r, uint32_t tris)
{
    char on[64] = "";
    if (r->triangles < tris) snprintf(on, sizeof on, " on %u of the %u triangles", r->triangles, tris);
    return snprintf(buf, len, "  %s%s: %u island%s (%u without UV area, %u reaching outside [0,1]), %.1f%% of its texels shared\n",
                    set, on, r->islands, r->islands == 1 ? "" : "s", r->degenerate_islands, r->outside_islands,
                    100.0 * r->overlap);
}

int nacre_mesh_summary(const nacre_mesh *m, char *buf, size_t len)
{
    int n = 0;
#define PUT(expr)                                                                   \
    do {                                                                            \
        int k_ = (expr);                                                            \
        if (k_ > 0) n += k_;                                                        \
    } while (0)
#define AT (buf && (size_t)n < len ? buf + n : NULL), (buf && (size_t)n < len ? len - (size_t)n : 0)
    PUT(snprintf(AT, "mesh %s: %u vertices, %u triangles, %.3g x %.3g x %.3g m\n", m->name ? m->name : "?",
                 m->vertex_count, m->index_count / 3, (double)(m->bounds_max[0] - m->bounds_min[0]),
                 (double)(m->bounds_max[1] - m->bounds_min[1]), (double)(m->bounds_max[2] - m->bounds_min[2])));
    PUT(report_line(AT, "UV0", &m->uv0_report, m->index_count / 3));
    if (m->uv1_report.present) PUT(report_line(AT, "UV1", &m->uv1_report, m->index_count / 3));
    const bool some_uv1 = m->uv1_report.present && m->uv1_report.triangles < m->index_count / 3;
    const char *const how[] = {"UV0 as it is", "TEXCOORD_1", "an atlas of UV0's islands",
                               some_uv1 ? "charts of the geometry, and TEXCOORD_1 where it is unique on the primitives "
                                          "that have it"
                                        : "charts of the geometry"};
    if (m->lightmap_uv == NACRE_LIGHTMAP_UV_NONE)
        PUT(snprintf(AT, "  lightmap_uv: none (light-map mode refuses this mesh: %s)\n", m->lightmap_problem));
    else
        PUT(snprintf(AT, "  lightmap_uv: %s (light maps use %s; %.1f%% of their texels shared)\n",
                     nacre_lightmap_uv_name(m->lightmap_uv), how[m->lightmap_uv < NACRE_LIGHTMAP_UV_NONE ? m->lightmap_uv : 0],
                     100.0 * m->lightmap_overlap));
#undef AT
#undef PUT
    return n;
}
