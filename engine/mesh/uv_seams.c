/* The chart map (uv_seams.h): which light-map chart each texel holds light of, and how far the
 * nearest texel of another chart is.
 *
 * Blurs read light maps across whatever lies beside a texel in the atlas, and a neighbouring
 * chart is another part of the surface, lit otherwise (docs/technique.md, "Chart seams"). The
 * dilation and the propagations read this map to take taps of the centre's chart only; the
 * distance lets a texel whose whole blur stays inside its chart read as before, so only texels
 * near a seam pay for the check. Made on the CPU from the light-map UV, once per mesh and
 * light-map size: the charts are fixed by the UV, and the same map serves the reference. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "uv_seams.h"

static uint32_t find(uint32_t *parent, uint32_t v)
{
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}

static void unite(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = find(parent, a), b = find(parent, b);
    if (a != b) parent[a < b ? b : a] = a < b ? a : b;
}

static const nacre_vertex *g_sort_vertices; /* qsort has no context argument in C11 */

static int by_lm_uv(const void *pa, const void *pb)
{
    const float *a = g_sort_vertices[*(const uint32_t *)pa].lm_uv, *b = g_sort_vertices[*(const uint32_t *)pb].lm_uv;
    for (int i = 0; i < 2; ++i)
        if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
    return 0;
}

/* Chart (1-based) of each vertex: joined by triangles and by equal light-map UVs. */
static uint32_t *vertex_charts(const nacre_mesh *m, uint32_t index_count, uint32_t *count)
{
    uint32_t n = m->vertex_count, *parent = malloc(sizeof *parent * n), *order = malloc(sizeof *order * n);
    if (!parent || !order) {
        free(parent), free(order);
        return NULL;
    }
    for (uint32_t v = 0; v < n; ++v) parent[v] = order[v] = v;
    for (uint32_t i = 0; i + 2 < index_count; i += 3) {
        unite(parent, m->indices[i], m->indices[i + 1]);
        unite(parent, m->indices[i], m->indices[i + 2]);
    }
    g_sort_vertices = m->vertices;
    qsort(order, n, sizeof *order, by_lm_uv);
    for (uint32_t i = 1; i < n; ++i)
        if (by_lm_uv(&order[i - 1], &order[i]) == 0) unite(parent, order[i - 1], order[i]);
    /* Roots are the smallest vertex of their set, so labels follow the first vertex of each;
     * only sets with a triangle count (a vertex no triangle uses is no chart). */
    uint32_t next = 0;
    for (uint32_t v = 0; v < n; ++v) order[v] = 0;
    for (uint32_t i = 0; i < index_count; ++i) {
        uint32_t r = find(parent, m->indices[i]);
        if (!order[r]) order[r] = ++next < 0xffffffu ? next : 0xffffffu;
    }
    for (uint32_t v = 0; v < n; ++v) parent[v] = find(parent, v);
    for (uint32_t v = 0; v < n; ++v) parent[v] = order[parent[v]];
    free(order);
    *count = next;
    return parent;
}

/* Texel centres inside triangle t get its chart (lightmap.frag's raster: centre sampling). */
static void raster(const nacre_mesh *m, const uint32_t *chart, uint32_t t, int S, uint32_t *lab)
{
    double x[3], y[3];
    for (int c = 0; c < 3; ++c) {
        const float *uv = m->vertices[m->indices[3 * t + (uint32_t)c]].lm_uv;
        x[c] = uv[0] * (double)S, y[c] = uv[1] * (double)S;
    }
    double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (!(area > 0 || area < 0)) return;
    double xmin = x[0] < x[1] ? x[0] : x[1], xmax = x[0] > x[1] ? x[0] : x[1];
    double ymin = y[0] < y[1] ? y[0] : y[1], ymax = y[0] > y[1] ? y[0] : y[1];
    xmin = xmin < x[2] ? xmin : x[2], xmax = xmax > x[2] ? xmax : x[2];
    ymin = ymin < y[2] ? ymin : y[2], ymax = ymax > y[2] ? ymax : y[2];
    if (!(xmax > 0 && ymax > 0 && xmin < S && ymin < S)) return;
    int i0 = (int)fmax(0, ceil(xmin - 0.5)), i1 = (int)fmin(S - 1, floor(xmax - 0.5));
    int j0 = (int)fmax(0, ceil(ymin - 0.5)), j1 = (int)fmin(S - 1, floor(ymax - 0.5));
    uint32_t id = chart[m->indices[3 * t]];
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            double px = i + 0.5, py = j + 0.5;
            double w0 = ((x[1] - px) * (y[2] - py) - (x[2] - px) * (y[1] - py)) / area;
            double w1 = ((x[2] - px) * (y[0] - py) - (x[0] - px) * (y[2] - py)) / area;
            if (w0 >= 0 && w1 >= 0 && 1.0 - w0 - w1 >= 0) lab[(size_t)j * S + i] = id;
        }
}

/* The two nearest distinct charts of a texel and their Chebyshev distances. */
typedef struct near2 {
    uint32_t id[2];
    uint16_t d[2];
} near2;

#define FAR 0xffffu

static void offer(near2 *p, uint32_t id, unsigned d)
{
    if (!id || d >= FAR) return;
    if (id == p->id[0]) {
        if (d < p->d[0]) p->d[0] = (uint16_t)d;
    } else if (d < p->d[0]) {
        p->id[1] = p->id[0], p->d[1] = p->d[0];
        p->id[0] = id, p->d[0] = (uint16_t)d;
    } else if (id == p->id[1]) {
        if (d < p->d[1]) p->d[1] = (uint16_t)d;
    } else if (d < p->d[1]) {
        p->id[1] = id, p->d[1] = (uint16_t)d;
    }
}

/* Chamfer sweeps (the 8 neighbours at distance 1: the chessboard distance, exact in a forward
 * and a backward pass) carrying the nearest chart, or with `both` the two nearest (twice over,
 * as a second chart can take a longer way round). Rows outside [j0, j1] hold nothing and are
 * skipped going in; a texel with nothing near stays FAR. */
static void sweep(near2 *n, int S, bool both)
{
    for (int pass = 0; pass < (both ? 4 : 2); ++pass) {
        const bool back = pass & 1;
        const int dj = back ? 1 : -1; /* the row already swept */
        for (int jj = 0; jj < S; ++jj) {
            const int j = back ? S - 1 - jj : jj;
            near2 *row = n + (size_t)j * S;
            const near2 *prev = (j + dj >= 0 && j + dj < S) ? n + (size_t)(j + dj) * S : NULL;
            for (int ii = 0; ii < S; ++ii) {
                const int i = back ? S - 1 - ii : ii, di = back ? 1 : -1;
                near2 *p = &row[i];
                const bool side = i + di >= 0 && i + di < S;
                const near2 *q[4] = {side ? &row[i + di] : NULL, prev ? &prev[i] : NULL,
                                     prev && i > 0 ? &prev[i - 1] : NULL, prev && i + 1 < S ? &prev[i + 1] : NULL};
                for (int k = 0; k < 4; ++k) {
                    if (!q[k] || q[k]->d[0] >= FAR - 1) continue;
                    if (q[k]->d[0] + 1u < p->d[both]) offer(p, q[k]->id[0], q[k]->d[0] + 1u);
                    if (both && q[k]->d[1] + 1u < p->d[1]) offer(p, q[k]->id[1], q[k]->d[1] + 1u);
                }
            }
        }
    }
}

nacre_result nacre_lm_chart_map(const nacre_mesh *m, int S, int reach, uint32_t *map, uint32_t *chart_count,
                                nacre_error *err)
{
    const size_t N = (size_t)S * S;
    const uint32_t count = m->lm_index_count > m->index_count ? m->lm_index_count : m->index_count;
    uint32_t charts = 0, *chart = vertex_charts(m, count, &charts);
    near2 *n = malloc(sizeof *n * N);
    if (!chart || !n) {
        free(chart), free(n);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for a %dx%d chart map", S, S);
    }
    memset(map, 0, sizeof *map * N);
    for (uint32_t t = m->index_count / 3; t < count / 3; ++t) raster(m, chart, t, S, map); /* skirts first */
    for (uint32_t t = 0; t < m->index_count / 3; ++t) raster(m, chart, t, S, map);
    free(chart);
    const near2 none = {{0, 0}, {FAR, FAR}};
    for (size_t i = 0; i < N; ++i) {
        n[i] = none;
        if (map[i]) n[i].id[0] = map[i], n[i].d[0] = 0;
    }
    sweep(n, S, false); /* the gutter: the nearest chart within reach */
    for (size_t i = 0; i < N; ++i) {
        map[i] = n[i].d[0] <= reach ? n[i].id[0] : 0;
        n[i] = none;
        if (map[i]) n[i].id[0] = map[i], n[i].d[0] = 0;
    }
    if (charts > 1) sweep(n, S, true); /* the distance to another chart, gutters included */
    for (size_t i = 0; i < N; ++i)
        if (map[i]) map[i] |= (uint32_t)(n[i].d[1] < 255 ? n[i].d[1] : 255) << 24;
    free(n);
    if (chart_count) *chart_count = charts;
    return NACRE_OK;
}
