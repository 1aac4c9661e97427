/* The sheets' offset directions on a curved mesh (docs/physics.md, section 1): vertices welded by
 * position, each position's direction d solving d.n_i = 1 for the normals met there (minimum
 * norm, least squares), so that faces meeting at a crease move in as one closed surface; and
 * what bounds the depth before the offset sheets fold. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "phys.h"

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static uint32_t find(uint32_t *parent, uint32_t i)
{
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

static const nacre_mesh *sort_mesh; /* qsort has no context argument */

static int by_x(const void *a, const void *b)
{
    float xa = sort_mesh->vertices[*(const uint32_t *)a].position[0];
    float xb = sort_mesh->vertices[*(const uint32_t *)b].position[0];
    return (xa > xb) - (xa < xb);
}

/* Vertices within tol of each other share a position: a sweep along x over the sorted order.
 * Generated meshes' seams agree only to float rounding (sin(2 pi) is not 0). */
static void weld(const nacre_mesh *m, uint32_t *parent, uint32_t *order)
{
    double diag = 0;
    for (int i = 0; i < 3; ++i) diag += (double)(m->bounds_max[i] - m->bounds_min[i]) * (m->bounds_max[i] - m->bounds_min[i]);
    const double tol = fmax(1e-6 * sqrt(diag), 1e-12);
    for (uint32_t k = 0; k < m->vertex_count; ++k) parent[k] = order[k] = k;
    sort_mesh = m;
    qsort(order, m->vertex_count, sizeof *order, by_x);
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        const float *p = m->vertices[order[i]].position;
        for (uint32_t j = i + 1; j < m->vertex_count; ++j) {
            const float *q = m->vertices[order[j]].position;
            if (q[0] - p[0] > tol) break;
            double dy = q[1] - p[1], dz = q[2] - p[2];
            if (dy * dy + dz * dz > tol * tol) continue;
            uint32_t a = find(parent, order[i]), b = find(parent, order[j]);
            if (a != b) parent[a < b ? b : a] = a < b ? a : b; /* the root is the lowest index */
        }
    }
    for (uint32_t k = 0; k < m->vertex_count; ++k) parent[k] = find(parent, k);
}

/* Eigenvalues w and eigenvectors (columns of v) of the symmetric 3x3 a (destroyed): cyclic Jacobi. */
static void eigen3(double a[3][3], double w[3], double v[3][3])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) v[i][j] = i == j;
    for (int sweep = 0; sweep < 50; ++sweep) {
        double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
        if (off < 1e-300) break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (a[p][q] == 0) continue;
                double th = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
                double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 3; ++k) { /* a = J^T a J */
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; ++k) {
                    double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq, v[k][q] = s * vkp + c * vkq;
                }
            }
    }
    for (int i = 0; i < 3; ++i) w[i] = a[i][i];
}

/* The direction d with d.n_i = 1 for the n distinct unit normals: the minimum-norm least-squares
 * solution, pinv(N^T N) N^T 1. One normal gives d = n; two give (n1 + n2) / (1 + n1.n2), the
 * mitre of a crease; three independent ones the corner where three offset planes meet. */
static void solve_direction(const double (*nrm)[3], int n, double d[3])
{
    double g[3][3] = {{0}}, b[3] = {0}, w[3], v[3][3];
    for (int k = 0; k < n; ++k)
        for (int i = 0; i < 3; ++i) {
            b[i] += nrm[k][i];
            for (int j = 0; j < 3; ++j) g[i][j] += nrm[k][i] * nrm[k][j];
        }
    eigen3(g, w, v);
    double wmax = fmax(w[0], fmax(w[1], w[2]));
    d[0] = d[1] = d[2] = 0;
    for (int e = 0; e < 3; ++e) {
        if (!(w[e] > 1e-9 * wmax)) continue; /* no normal spans that direction: leave it out */
        double c = (v[0][e] * b[0] + v[1][e] * b[1] + v[2][e] * b[2]) / w[e];
        for (int i = 0; i < 3; ++i) d[i] += c * v[i][e];
    }
}

static const uint32_t *sort_weld;

static int by_weld(const void *a, const void *b)
{
    uint32_t wa = sort_weld[*(const uint32_t *)a], wb = sort_weld[*(const uint32_t *)b];
    return (wa > wb) - (wa < wb);
}

typedef struct edge {
    uint32_t lo, hi; /* welded ends, lo < hi */
    uint32_t a, b;   /* the vertices, in the triangle's order */
} edge;

static int by_ends(const void *x, const void *y)
{
    const edge *a = x, *b = y;
    if (a->lo != b->lo) return (a->lo > b->lo) - (a->lo < b->lo);
    return (a->hi > b->hi) - (a->hi < b->hi);
}

/* The directions: for each welded position, the distinct normals met there solved together. */
static bool directions(const nacre_mesh *m, const uint32_t *parent, uint32_t *order, phys_offsets *o)
{
    double (*nrm)[3] = malloc(sizeof *nrm * (m->vertex_count ? m->vertex_count : 1));
    if (!nrm) return false;
    sort_weld = parent;
    for (uint32_t k = 0; k < m->vertex_count; ++k) order[k] = k;
    qsort(order, m->vertex_count, sizeof *order, by_weld);
    for (uint32_t s = 0, e; s < m->vertex_count; s = e) {
        int n = 0;
        for (e = s; e < m->vertex_count && parent[order[e]] == parent[order[s]]; ++e) {
            double v[3], len = 0;
            for (int i = 0; i < 3; ++i) v[i] = m->vertices[order[e]].normal[i], len += v[i] * v[i];
            len = sqrt(len);
            if (!(len > 0)) continue;
            for (int i = 0; i < 3; ++i) v[i] /= len;
            bool seen = false; /* seams repeat the same normal */
            for (int j = 0; j < n && !seen; ++j) seen = dot3(nrm[j], v) > 1 - 1e-6;
            if (!seen) memcpy(nrm[n++], v, sizeof v);
        }
        double d[3] = {0, 0, 0};
        if (n > 0) solve_direction((const double (*)[3])nrm, n, d);
        for (uint32_t k = s; k < e; ++k) memcpy(o->dir[order[k]], d, sizeof d);
        if (sqrt(dot3(d, d)) > o->max_len) o->max_len = sqrt(dot3(d, d)), o->max_len_vertex = order[s];
    }
    free(nrm);
    return true;
}

/* Edges between welded positions: closed when each has exactly two triangles, the others the
 * boundary; and each edge's rate of shrinking per unit depth, (dd.dp) / |dp|^2 (the offset edge
 * is dp - z dd: it reverses, the sheet folds, at z = 1 / rate; on a sphere of radius R the rate
 * is 1 / R). */
static bool edges(const nacre_mesh *m, const uint32_t *parent, phys_offsets *o)
{
    uint32_t tris = m->index_count / 3, n = 0;
    edge *e = malloc(sizeof *e * 3 * (size_t)(tris ? tris : 1));
    if (!e) return false;
    for (uint32_t t = 0; t < tris; ++t)
        for (int j = 0; j < 3; ++j) {
            uint32_t a = m->indices[3 * t + j], b = m->indices[3 * t + (j + 1) % 3];
            uint32_t wa = parent[a], wb = parent[b];
            if (wa == wb) continue; /* a pole's collapsed edge */
            e[n++] = (edge){wa < wb ? wa : wb, wa < wb ? wb : wa, a, b};
            double dp[3], dd[3];
            for (int i = 0; i < 3; ++i) {
                dp[i] = (double)m->vertices[b].position[i] - m->vertices[a].position[i];
                dd[i] = o->dir[b][i] - o->dir[a][i];
            }
            double rate = dot3(dd, dp) / dot3(dp, dp);
            if (rate > o->max_curvature) o->max_curvature = rate, o->max_curvature_vertex = a;
        }
    qsort(e, n, sizeof *e, by_ends);
    o->closed = n > 0;
    o->boundary = malloc(sizeof *o->boundary * 2 * (size_t)(n ? n : 1));
    if (!o->boundary) {
        free(e);
        return false;
    }
    for (uint32_t s = 0, f; s < n; s = f) {
        for (f = s; f < n && e[f].lo == e[s].lo && e[f].hi == e[s].hi; ++f) {
        }
        if (f - s != 2) o->closed = false;
        if (f - s == 1) o->boundary[2 * o->boundary_count] = e[s].a, o->boundary[2 * o->boundary_count++ + 1] = e[s].b;
    }
    free(e);
    return true;
}

bool phys_offsets_build(const nacre_mesh *mesh, phys_offsets *o, nacre_error *err)
{
    memset(o, 0, sizeof *o);
    uint32_t nv = mesh->vertex_count;
    uint32_t *parent = malloc(sizeof *parent * (nv ? nv : 1)), *order = malloc(sizeof *order * (nv ? nv : 1));
    o->dir = calloc(nv ? nv : 1, sizeof *o->dir);
    bool ok = parent && order && o->dir;
    if (ok) {
        weld(mesh, parent, order);
        ok = directions(mesh, parent, order, o) && edges(mesh, parent, o);
    }
    free(parent);
    free(order);
    if (!ok) {
        phys_offsets_free(o);
        return phys_fail(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    }
    return true;
}

void phys_offsets_free(phys_offsets *o)
{
    free(o->dir);
    free(o->boundary);
    memset(o, 0, sizeof *o);
}
