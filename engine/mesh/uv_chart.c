/* Charts from the geometry (uv_chart.h): a light-map UV for meshes whose UV0 cannot serve.
 *
 * Triangles are grown into regions across the edges they share in position (UV0 plays no
 * part), largest triangle first: a neighbour joins while its normal stays within CONE_DEG of
 * the region's area-weighted normal and within SEED_DEG of the seed's, so every chart projects
 * onto the plane of its mean normal with every triangle facing the same way. A chart whose
 * projection still folds over itself (a surface curling back within the cone) is dissolved
 * and its triangles grown again with half the cone, down to single triangles, which cannot
 * overlap; so the result is always unique. The atlas (uv_atlas.c) then projects each chart
 * onto that plane, scales it to the texel density of the rest and packs it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_uv.h"
#include "uv_chart.h"

#define CONE_DEG 50.0
#define SEED_DEG 70.0
#define MIN_CONE_DEG 3.0
/* A projected triangle must face the chart's normal by at least this cosine: steeper ones are
 * squeezed to slivers in the projection and hold no texels. */
#define FACING_MIN 0.25

typedef struct tri_info {
    double n[3]; /* unit normal */
    double area;
    int bend;    /* curvature class (curvature_class): charts hold one class each */
} tri_info;

/* The texel of the default light map, roughly, before packing: sqrt(area / fill) / 512 with a
 * quarter of the atlas filled, as charts of real models measure. */
#define FILL_GUESS 0.25
/* Curvature x texel below which a triangle is flat for the light map (the light between two
 * texels bends less than that many radians); above, classes of a factor of two each. */
#define BEND_FLAT 0.15

/* How fast the vertex normals of triangle t turn, in radians per metre along its edges. */
static double tri_curvature(const nacre_mesh *m, uint32_t t)
{
    double k = 0;
    for (int e = 0; e < 3; ++e) {
        const nacre_vertex *a = &m->vertices[m->indices[3 * t + e]], *b = &m->vertices[m->indices[3 * t + (e + 1) % 3]];
        double d2 = 0, c = 0, la = 0, lb = 0;
        for (int i = 0; i < 3; ++i) {
            double d = (double)a->position[i] - b->position[i];
            d2 += d * d, c += (double)a->normal[i] * b->normal[i];
            la += (double)a->normal[i] * a->normal[i], lb += (double)b->normal[i] * b->normal[i];
        }
        if (!(d2 > 0) || !(la > 0) || !(lb > 0)) continue;
        double ang = acos(fmax(-1.0, fmin(1.0, c / sqrt(la * lb))));
        k = fmax(k, ang / sqrt(d2));
    }
    return isfinite(k) ? k : 0;
}

/* 0 for flat, else 1 + log2 of curvature x texel over BEND_FLAT: a tight bevel or a thin cable
 * gets charts of its own, and the atlas's texel floor per radian of turn (uv_atlas.c) then gives
 * them the texels across that their light needs; mixed into a broad chart they would get only
 * its texel size. */
static int curvature_class(double k, double texel)
{
    double x = k * texel / BEND_FLAT;
    return x < 1 ? 0 : 1 + (int)fmin(30.0, floor(log2(x)));
}

static void tri_normal(const nacre_mesh *m, uint32_t t, tri_info *o)
{
    const float *p0 = m->vertices[m->indices[3 * t]].position, *p1 = m->vertices[m->indices[3 * t + 1]].position,
                *p2 = m->vertices[m->indices[3 * t + 2]].position;
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) e1[k] = (double)p1[k] - p0[k], e2[k] = (double)p2[k] - p0[k];
    double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    o->area = 0.5 * nacre_uv_world_area2(m, t);
    for (int k = 0; k < 3; k++) o->n[k] = o->area > 0 && l > 0 ? c[k] / l : 0.0;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void unit3(const double v[3], double o[3])
{
    double l = sqrt(dot3(v, v));
    for (int k = 0; k < 3; k++) o[k] = l > 0 ? v[k] / l : 0.0;
}

static bool same_normal(const nacre_vertex *a, const nacre_vertex *b)
{
    const float *x = a->normal, *y = b->normal;
    float xx = x[0] * x[0] + x[1] * x[1] + x[2] * x[2], yy = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
    if (!(xx > 1e-12f) || !(yy > 1e-12f)) return true; /* no normal says nothing of an edge */
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2] > 0.9995f * sqrtf(xx * yy);
}

/* Whether corners ea and eb (3t + c: the edge from corner c to the next) share their normals at
 * both ends. Where a file splits the normals along an edge (a hard edge), the light jumps there:
 * a chart that ran on across it would blend the two sides' light into one texel. */
static bool smooth_edge(const nacre_mesh *m, const uint32_t *canon, uint32_t ea, uint32_t eb)
{
    uint32_t a0 = m->indices[ea], a1 = m->indices[ea - ea % 3 + (ea % 3 + 1) % 3];
    uint32_t b0 = m->indices[eb], b1 = m->indices[eb - eb % 3 + (eb % 3 + 1) % 3];
    if (canon[a0] != canon[b0]) {
        uint32_t t = b0;
        b0 = b1, b1 = t;
    }
    return same_normal(&m->vertices[a0], &m->vertices[b0]) && same_normal(&m->vertices[a1], &m->vertices[b1]);
}

/* Neighbours across position-welded edges (with hard_edges, only those with the same normals at
 * both ends): nb[3t + c] is the triangle across edge c of t
 * (UINT32_MAX: none; of three or more triangles on one edge, the next one round). */
static bool adjacency(const nacre_mesh *m, const tri_info *ti, bool hard_edges, uint32_t *nb)
{
    const uint32_t tris = m->index_count / 3;
    static const float zero[2] = {0, 0};
    uint32_t *canon = malloc(sizeof *canon * (m->vertex_count ? m->vertex_count : 1));
    nacre_uv_edge *e = malloc(sizeof *e * 3 * (size_t)(tris ? tris : 1));
    if (!canon || !e || !nacre_uv_weld(m, (nacre_uv_set){zero, 0}, canon)) {
        free(canon), free(e);
        return false;
    }
    size_t ne = 0;
    for (size_t i = 0; i < 3 * (size_t)tris; ++i) nb[i] = UINT32_MAX;
    for (uint32_t t = 0; t < tris; ++t)
        for (int c = 0; ti[t].area > 0 && c < 3; ++c) {
            uint32_t a = canon[m->indices[3 * t + c]], b = canon[m->indices[3 * t + (c + 1) % 3]];
            if (a != b) e[ne++] = (nacre_uv_edge){a < b ? a : b, a < b ? b : a, 3 * t + (uint32_t)c};
        }
    qsort(e, ne, sizeof *e, nacre_uv_edge_cmp);
    for (size_t i = 0; i < ne;) {
        size_t j = i;
        while (j < ne && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
        for (size_t k = i; j - i > 1 && k < j; ++k) /* the next one round whose normals agree */
            for (size_t q = 1; q < j - i; ++q) {
                const nacre_uv_edge *o = &e[i + (k - i + q) % (j - i)];
                if (!hard_edges || smooth_edge(m, canon, e[k].tri, o->tri)) {
                    nb[e[k].tri] = o->tri / 3;
                    break;
                }
            }
        i = j;
    }
    free(canon), free(e);
    return true;
}

typedef struct by_area {
    double area;
    uint32_t tri;
} by_area;

static int cmp_area(const void *pa, const void *pb)
{
    const by_area *a = pa, *b = pb;
    if (a->area != b->area) return a->area > b->area ? -1 : 1;
    return a->tri < b->tri ? -1 : a->tri > b->tri;
}

/* Grows charts over the triangles with chart[t] == FREE, numbering them from *count on. */
#define FREE (UINT32_MAX - 1)
static void grow(const tri_info *ti, const uint32_t *nb, const by_area *order, uint32_t tris, double cone_deg,
                 bool classes, uint32_t *chart, uint32_t *count, uint32_t *queue)
{
    /* a negative cone joins nothing: every triangle its own chart */
    const double cos_cone = cone_deg < 0 ? 2.0 : cos(cone_deg * 3.14159265358979323846 / 180.0);
    const double cos_seed = cos(fmin(SEED_DEG, 1.4 * cone_deg) * 3.14159265358979323846 / 180.0);
    for (uint32_t s = 0; s < tris; ++s) {
        uint32_t seed = order[s].tri;
        if (chart[seed] != FREE) continue;
        uint32_t c = (*count)++, head = 0, tail = 0;
        double sum[3], mean[3];
        for (int k = 0; k < 3; k++) sum[k] = ti[seed].n[k] * ti[seed].area;
        chart[seed] = c;
        queue[tail++] = seed;
        while (head < tail) {
            uint32_t t = queue[head++];
            unit3(sum, mean);
            for (int e = 0; e < 3; ++e) {
                uint32_t u = nb[3 * t + e];
                if (u == UINT32_MAX || chart[u] != FREE) continue;
                if (dot3(ti[u].n, mean) < cos_cone || dot3(ti[u].n, ti[seed].n) < cos_seed) continue;
                if (classes && ti[u].bend != ti[seed].bend) continue;
                chart[u] = c;
                for (int k = 0; k < 3; k++) sum[k] += ti[u].n[k] * ti[u].area;
                queue[tail++] = u;
            }
        }
    }
}

/* Per chart: its mean normal's plane; then whether every triangle faces it and the projection
 * covers no grid cell twice. Charts that fail have their triangles set FREE again; returns how
 * many failed, or -1 when out of memory. */
static long check(const nacre_mesh *m, const tri_info *ti, uint32_t tris, uint32_t *chart, uint32_t first,
                  uint32_t count)
{
    const uint32_t n = count - first;
    if (n == 0) return 0;
    double (*sum)[3] = calloc(n, sizeof *sum);
    uint32_t *start = calloc((size_t)n + 1, sizeof *start), *list = malloc(sizeof *list * (tris ? tris : 1));
    bool *bad = calloc(n, sizeof *bad);
    float *uv = malloc(sizeof *uv * 6 * (size_t)(tris ? tris : 1));
    uint32_t *idx = malloc(sizeof *idx * 3 * (size_t)(tris ? tris : 1));
    long failed = -1;
    if (!sum || !start || !list || !bad || !uv || !idx) goto done;
    for (uint32_t t = 0; t < tris; ++t) {
        if (chart[t] >= FREE || chart[t] < first) continue;
        uint32_t c = chart[t] - first;
        for (int k = 0; k < 3; k++) sum[c][k] += ti[t].n[k] * ti[t].area;
        start[c + 1]++;
    }
    for (uint32_t c = 0; c < n; ++c) start[c + 1] += start[c];
    {
        uint32_t *fill = malloc(sizeof *fill * n);
        if (!fill) goto done;
        memcpy(fill, start, sizeof *fill * n);
        for (uint32_t t = 0; t < tris; ++t)
            if (chart[t] < FREE && chart[t] >= first) list[fill[chart[t] - first]++] = t;
        free(fill);
    }
    failed = 0;
    for (uint32_t c = 0; c < n; ++c) {
        const uint32_t k0 = start[c], k1 = start[c + 1];
        if (k1 - k0 <= 1) continue; /* one triangle is always fine */
        double N[3], ax[2][3];
        unit3(sum[c], N);
        nacre_uv_plane_axes(N, ax);
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (uint32_t k = k0; k < k1 && !bad[c]; ++k) {
            uint32_t t = list[k];
            if (dot3(ti[t].n, N) < FACING_MIN) bad[c] = true;
            for (int v = 0; v < 3; ++v) {
                const float *p = m->vertices[m->indices[3 * t + v]].position;
                for (int a = 0; a < 2; ++a) {
                    double q = ax[a][0] * p[0] + ax[a][1] * p[1] + ax[a][2] * p[2];
                    uv[6 * (k - k0) + 2 * v + a] = (float)q;
                    lo[a] = fmin(lo[a], q), hi[a] = fmax(hi[a], q);
                }
                idx[3 * (k - k0) + v] = 3 * (k - k0) + (uint32_t)v;
            }
        }
        if (!bad[c]) {
            double ext = fmax(hi[0] - lo[0], hi[1] - lo[1]), overlap = 0;
            if (!(ext > 0)) ext = 1;
            for (uint32_t k = 0; k < 3 * (k1 - k0); ++k)
                for (int a = 0; a < 2; ++a) uv[2 * k + a] = (float)((uv[2 * k + a] - lo[a]) / ext);
            /* cells about a triangle's size: folds of a few triangles show, a big chart stays cheap */
            int g = (int)fmin(512.0, fmax(16.0, 2.0 * sqrt((double)(k1 - k0))));
            if (!nacre_uv_overlap((nacre_uv_set){uv, 2}, idx, 3 * (k1 - k0), g, &overlap)) {
                failed = -1;
                goto done;
            }
            bad[c] = overlap > 0;
        }
        if (bad[c]) {
            failed++;
            for (uint32_t k = k0; k < k1; ++k) chart[list[k]] = FREE;
        }
    }
done:
    free(sum), free(start), free(list), free(bad), free(uv), free(idx);
    return failed;
}

bool nacre_uv_charts(const nacre_mesh *m, bool hard_edges, uint32_t *chart, uint32_t *chart_count)
{
    const uint32_t tris = m->index_count / 3;
    tri_info *ti = malloc(sizeof *ti * (tris ? tris : 1));
    uint32_t *nb = malloc(sizeof *nb * 3 * (size_t)(tris ? tris : 1)), *queue = malloc(sizeof *queue * (tris ? tris : 1));
    by_area *order = malloc(sizeof *order * (tris ? tris : 1));
    bool ok = ti && nb && queue && order;
    double total = 0;
    for (uint32_t t = 0; ok && t < tris; ++t) {
        tri_normal(m, t, &ti[t]);
        order[t] = (by_area){ti[t].area, t};
        chart[t] = ti[t].area > 0 ? FREE : UINT32_MAX;
        total += ti[t].area;
    }
    const double texel = sqrt(total / FILL_GUESS) / 512.0;
    for (uint32_t t = 0; ok && t < tris; ++t) ti[t].bend = ti[t].area > 0 ? curvature_class(tri_curvature(m, t), texel) : 0;
    ok = ok && adjacency(m, ti, hard_edges, nb);
    if (ok) qsort(order, tris, sizeof *order, cmp_area);
    uint32_t count = 0;
    for (double cone = CONE_DEG; ok; cone *= 0.5) {
        uint32_t first = count;
        grow(ti, nb, order, tris, cone < MIN_CONE_DEG ? -1.0 : cone, hard_edges, chart, &count, queue);
        if (cone < MIN_CONE_DEG) break; /* single triangles: nothing left to fold */
        long failed = check(m, ti, tris, chart, first, count);
        if (failed < 0) ok = false;
        if (failed <= 0) break;
    }
    if (ok) { /* number the charts densely: dissolved ones left gaps */
        uint32_t *renum = malloc(sizeof *renum * (count ? count : 1)), n = 0;
        ok = renum != NULL;
        for (uint32_t c = 0; ok && c < count; ++c) renum[c] = UINT32_MAX;
        for (uint32_t t = 0; ok && t < tris; ++t) {
            if (chart[t] == UINT32_MAX) continue;
            if (renum[chart[t]] == UINT32_MAX) renum[chart[t]] = n++;
            chart[t] = renum[chart[t]];
        }
        free(renum);
        count = n;
    }
    free(ti), free(nb), free(queue), free(order);
    *chart_count = ok ? count : 0;
    return ok;
}
