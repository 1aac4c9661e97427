/* Ray casting for the reference camera: a bounding-volume hierarchy over the mesh's triangles
 * (midpoint splits of the centroid bounds, leaves of at most 4) and Moller-Trumbore tests in
 * double precision. Back faces are culled like the GPU's camera pass (counter-clockwise front
 * faces), and equal depths resolve to the lower triangle index like a LESS depth test. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "ref_bvh.h"

#define LEAF_MAX 4
#define STACK_MAX 128

static void tri_vertex(const nacre_mesh *m, uint32_t tri, int corner, double out[3])
{
    const float *p = m->vertices[m->indices[3 * tri + (uint32_t)corner]].position;
    out[0] = p[0], out[1] = p[1], out[2] = p[2];
}

typedef struct build_item {
    int node, first, count;
} build_item;

nacre_result ref_bvh_build(ref_bvh *b, const nacre_mesh *mesh, nacre_error *err)
{
    memset(b, 0, sizeof *b);
    b->mesh = mesh;
    const uint32_t n = mesh->index_count / 3;
    b->tris = malloc(sizeof *b->tris * (n ? n : 1));
    b->nodes = malloc(sizeof *b->nodes * (2 * (size_t)n + 1));
    double *cent = malloc(sizeof(double) * 3 * (n ? n : 1));
    build_item *stack = malloc(sizeof *stack * (2 * (size_t)n + 1));
    if (!b->tris || !b->nodes || !cent || !stack) {
        free(cent), free(stack), ref_bvh_free(b);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the ray-casting hierarchy");
    }
    for (uint32_t t = 0; t < n; ++t) {
        double v[3][3];
        for (int c = 0; c < 3; ++c) tri_vertex(mesh, t, c, v[c]);
        for (int a = 0; a < 3; ++a) cent[3 * t + a] = (v[0][a] + v[1][a] + v[2][a]) / 3.0;
        b->tris[t] = t;
    }
    int sp = 0;
    b->node_count = 1;
    stack[sp++] = (build_item){0, 0, (int)n};
    while (sp > 0) {
        build_item it = stack[--sp];
        ref_bvh_node *node = &b->nodes[it.node];
        double clo[3] = {INFINITY, INFINITY, INFINITY}, chi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (int a = 0; a < 3; ++a) node->lo[a] = INFINITY, node->hi[a] = -INFINITY;
        for (int i = it.first; i < it.first + it.count; ++i) {
            uint32_t t = b->tris[i];
            for (int c = 0; c < 3; ++c) {
                double v[3];
                tri_vertex(mesh, t, c, v);
                for (int a = 0; a < 3; ++a) node->lo[a] = fmin(node->lo[a], v[a]), node->hi[a] = fmax(node->hi[a], v[a]);
            }
            for (int a = 0; a < 3; ++a) clo[a] = fmin(clo[a], cent[3 * t + a]), chi[a] = fmax(chi[a], cent[3 * t + a]);
        }
        if (it.count <= LEAF_MAX) {
            node->first = it.first, node->count = it.count;
            continue;
        }
        int axis = 0;
        for (int a = 1; a < 3; ++a)
            if (chi[a] - clo[a] > chi[axis] - clo[axis]) axis = a;
        const double mid = 0.5 * (clo[axis] + chi[axis]);
        int i = it.first, j = it.first + it.count - 1;
        while (i <= j) {
            if (cent[3 * b->tris[i] + axis] < mid) i++;
            else {
                uint32_t tmp = b->tris[i];
                b->tris[i] = b->tris[j], b->tris[j--] = tmp;
            }
        }
        int left = i - it.first;
        if (left == 0 || left == it.count) left = it.count / 2; /* all centroids equal: split by count */
        node->first = b->node_count, node->count = 0;
        b->node_count += 2;
        stack[sp++] = (build_item){node->first, it.first, left};
        stack[sp++] = (build_item){node->first + 1, it.first + left, it.count - left};
    }
    free(cent);
    free(stack);
    return NACRE_OK;
}

void ref_bvh_free(ref_bvh *b)
{
    free(b->nodes);
    free(b->tris);
    memset(b, 0, sizeof *b);
}

static bool slab(const ref_bvh_node *n, const double o[3], const double inv[3], double tmax)
{
    double t0 = 0, t1 = tmax;
    for (int a = 0; a < 3; ++a) {
        double ta = (n->lo[a] - o[a]) * inv[a], tb = (n->hi[a] - o[a]) * inv[a];
        if (ta > tb) {
            double s = ta;
            ta = tb, tb = s;
        }
        if (ta > t0) t0 = ta;
        if (tb < t1) t1 = tb;
        if (!(t0 <= t1)) return false;
    }
    return true;
}

static void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1], o[1] = a[2] * b[0] - a[0] * b[2], o[2] = a[0] * b[1] - a[1] * b[0];
}

int64_t ref_bvh_hit(const ref_bvh *b, const double o[3], const double d[3], double *t_out, double *b1_out,
                    double *b2_out)
{
    if (b->node_count == 0) return -1;
    double inv[3];
    for (int a = 0; a < 3; ++a) inv[a] = 1.0 / d[a]; /* +-inf on axis-parallel rays: slab() copes */
    int stack[STACK_MAX], sp = 0;
    stack[sp++] = 0;
    int64_t best = -1;
    double best_t = 1.0 + 1e-12;
    while (sp > 0) {
        const ref_bvh_node *n = &b->nodes[stack[--sp]];
        if (!slab(n, o, inv, best_t)) continue;
        if (n->count == 0) {
            if (sp + 2 > STACK_MAX) continue; /* cannot happen for meshes of sane depth */
            stack[sp++] = n->first + 1;
            stack[sp++] = n->first;
            continue;
        }
        for (int i = n->first; i < n->first + n->count; ++i) {
            uint32_t tri = b->tris[i];
            double v0[3], v1[3], v2[3], e1[3], e2[3], pv[3], tv[3], qv[3];
            tri_vertex(b->mesh, tri, 0, v0), tri_vertex(b->mesh, tri, 1, v1), tri_vertex(b->mesh, tri, 2, v2);
            for (int a = 0; a < 3; ++a) e1[a] = v1[a] - v0[a], e2[a] = v2[a] - v0[a], tv[a] = o[a] - v0[a];
            cross(d, e2, pv);
            double det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
            if (!(det > 0)) continue; /* back face, edge-on or degenerate */
            double u = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) / det;
            if (u < 0 || u > 1) continue;
            cross(tv, e1, qv);
            double v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) / det;
            if (v < 0 || u + v > 1) continue;
            double t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
            if (t < 0 || t > best_t) continue;
            if (t == best_t && best >= 0 && (int64_t)tri > best) continue;
            best = tri, best_t = t, *t_out = t, *b1_out = u, *b2_out = v;
        }
    }
    return best;
}
