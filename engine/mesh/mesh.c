/* Meshes: the built-in shapes, glTF files via the io island, and the per-vertex data every mesh
 * gets here (normals, tangents, UV density, bounds).
 *
 * Conventions: +Y up, the default camera looks at the mesh from +Z, front faces wind CCW, and
 * v = 0 is the top row of a texture (as in glTF). The tangent t points along +u; the bitangent
 * b = w * cross(n, t) points along -v ("up" in the texture), which is glTF's and MikkTSpace's
 * convention, so OpenGL-style (+Y up) normal maps work unchanged and an unmirrored mapping has
 * w = +1. w is always derived from the UVs, also for tangents read from a file, so the shaders
 * can rely on it when they turn a tangent-space offset into a UV offset. Where tangents are made
 * here, a vertex shared by triangles of both UV orientations (a mirror seam) is split first, as
 * MikkTSpace does (split_handedness).
 */
#include "nacre/mesh.h"

#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "error.h"
#include "io.h"
#include "mesh_build.h"
#include "mesh_uv.h"

#define PI 3.14159265358979323846

static const char *const builtin_names[] = {"sphere", "plane", "cube", "heart"};

bool nacre_mesh_is_builtin(const char *name)
{
    if (!name) return false;
    for (size_t i = 0; i < sizeof builtin_names / sizeof builtin_names[0]; i++)
        if (strcmp(name, builtin_names[i]) == 0) return true;
    return false;
}

void nacre_mesh_destroy(nacre_mesh *m)
{
    if (!m) return;
    free(m->name);
    free(m->vertices);
    free(m->indices);
    free(m);
}

static char *copy_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static nacre_mesh *mesh_alloc(const char *name, uint32_t nv, uint32_t ni)
{
    nacre_mesh *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->name = copy_string(name);
    m->vertices = calloc(nv, sizeof *m->vertices);
    m->indices = calloc(ni, sizeof *m->indices);
    if (!m->name || !m->vertices || !m->indices) {
        nacre_mesh_destroy(m);
        return NULL;
    }
    m->vertex_count = nv;
    m->index_count = ni;
    for (uint32_t i = 0; i < nv; i++)
        for (int k = 0; k < 4; k++) m->vertices[i].color[k] = 1.0f;
    return m;
}

/* ---- small double-precision vector helpers ---- */

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double *a, const double *b, double *o)
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x, o[1] = y, o[2] = z;
}

/* Normalises in place; false (v untouched) when v is zero or not finite. */
static bool normalize3(double *v)
{
    double len = sqrt(dot3(v, v));
    if (!(len > 1e-30) || !isfinite(len)) return false;
    v[0] /= len, v[1] /= len, v[2] /= len;
    return true;
}

/* Any unit vector perpendicular to the unit vector n. */
static void any_perpendicular(const double *n, double *t)
{
    double axis[3] = {0, 0, 0};
    double ax = fabs(n[0]), ay = fabs(n[1]), az = fabs(n[2]);
    axis[ax <= ay && ax <= az ? 0 : (ay <= az ? 1 : 2)] = 1.0;
    double d = dot3(n, axis);
    for (int k = 0; k < 3; k++) t[k] = axis[k] - d * n[k];
    if (!normalize3(t)) t[0] = 1, t[1] = 0, t[2] = 0;
}

/* Gram-Schmidt: src minus its n component, normalised; false when src is (nearly) parallel to n
 * or zero, where its direction would be noise. */
static bool orthogonal_to(const double *n, const double *src, double *t)
{
    double d = dot3(n, src), len = sqrt(dot3(src, src));
    for (int k = 0; k < 3; k++) t[k] = src[k] - d * n[k];
    return isfinite(len) && sqrt(dot3(t, t)) > 1e-6 * len && normalize3(t);
}

/* ---- per-vertex data for every mesh ---- */

/* Per vertex accumulators, in double so large meshes keep their precision. */
typedef struct accum {
    double n[3];   /* area-weighted face normals */
    double t[3];   /* area-weighted unit dP/du */
    double b[3];   /* area-weighted unit dP/dv */
    double dens[2];
    double weight; /* area of the UV-valid triangles around the vertex */
} accum;

/* Mesh-wide sums over the triangles whose UV Jacobian is usable. */
typedef struct tri_stats {
    double area, du, dv;       /* area and area-weighted |dP/du|, |dP/dv| */
    double any_area;           /* area of all non-sliver triangles */
    double umin, umax, vmin, vmax;
    uint32_t valid;
} tri_stats;

/* A triangle's edges from its first corner and their cross product (twice its area, along its
 * face normal). */
static void tri_edges(const nacre_vertex *v0, const nacre_vertex *v1, const nacre_vertex *v2, double *e1, double *e2,
                      double *c)
{
    for (int k = 0; k < 3; k++) {
        e1[k] = (double)v1->position[k] - v0->position[k];
        e2[k] = (double)v2->position[k] - v0->position[k];
    }
    cross3(e1, e2, c);
}

/* Per triangle: the face normal (into acc[].n), and from the UV Jacobian the directions and
 * lengths of dP/du and dP/dv (into acc[].t, .b, .dens, weighted by area). */
static void accumulate_triangles(const nacre_mesh *m, accum *acc, tri_stats *st)
{
    *st = (tri_stats){.umin = INFINITY, .vmin = INFINITY};
    for (uint32_t f = 0; f < m->index_count / 3; f++) {
        const uint32_t *ix = &m->indices[f * 3];
        const nacre_vertex *v0 = &m->vertices[ix[0]], *v1 = &m->vertices[ix[1]], *v2 = &m->vertices[ix[2]];
        double e1[3], e2[3], c[3];
        tri_edges(v0, v1, v2, e1, e2, c);
        double area2 = sqrt(dot3(c, c));
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++) acc[ix[j]].n[k] += c[k]; /* |c| = 2 * area */
        /* A sliver whose angle is below ~1e-12 rad has no meaningful UV Jacobian. */
        if (!(area2 > 1e-12 * (dot3(e1, e1) + dot3(e2, e2)))) continue;
        st->any_area += area2;
        double du1 = (double)v1->uv[0] - v0->uv[0], dv1 = (double)v1->uv[1] - v0->uv[1];
        double du2 = (double)v2->uv[0] - v0->uv[0], dv2 = (double)v2->uv[1] - v0->uv[1];
        double T[3], B[3]; /* dP/du, dP/dv */
        if (!nacre_uv_solve(e1, e2, du1, dv1, du2, dv2, T, B)) continue;
        double lu = sqrt(dot3(T, T)), lv = sqrt(dot3(B, B));
        if (!(lu > 0.0) || !(lv > 0.0) || !isfinite(lu) || !isfinite(lv)) continue;
        double A = 0.5 * area2;
        for (int j = 0; j < 3; j++) {
            accum *a = &acc[ix[j]];
            for (int k = 0; k < 3; k++) {
                a->t[k] += A * T[k] / lu;
                a->b[k] += A * B[k] / lv;
            }
            a->dens[0] += A * lu;
            a->dens[1] += A * lv;
            a->weight += A;
        }
        st->area += A;
        st->du += A * lu;
        st->dv += A * lv;
        st->umin = fmin(st->umin, lu), st->umax = fmax(st->umax, lu);
        st->vmin = fmin(st->vmin, lv), st->vmax = fmax(st->vmax, lv);
        st->valid++;
    }
}

/* One vertex's final normal, tangent (w always derived from the UVs where it can be) and
 * density; given normals/tangents win where usable. */
static void resolve_vertex(nacre_vertex *v, const accum *a, bool have_normals, bool have_tangents,
                           double mean_u, double mean_v)
{
    double n[3] = {a->n[0], a->n[1], a->n[2]};
    bool n_ok = normalize3(n);
    if (have_normals) {
        double g[3] = {v->normal[0], v->normal[1], v->normal[2]};
        if (normalize3(g)) memcpy(n, g, sizeof n), n_ok = true;
    }
    if (!n_ok) n[0] = 0, n[1] = 0, n[2] = 1; /* a vertex on no triangle with area */

    /* The given tangent first, then the accumulated one, then any perpendicular. */
    double t[3];
    const double given[3] = {v->tangent[0], v->tangent[1], v->tangent[2]};
    if (!(have_tangents && orthogonal_to(n, given, t)) && !orthogonal_to(n, a->t, t))
        any_perpendicular(n, t);

    double w = have_tangents && v->tangent[3] < 0.0f ? -1.0 : 1.0;
    double nxt[3];
    cross3(n, t, nxt);
    double hb = dot3(nxt, a->b);
    if (hb != 0.0 && isfinite(hb)) w = hb > 0.0 ? -1.0 : 1.0; /* b must point along -v */

    for (int k = 0; k < 3; k++) {
        v->normal[k] = (float)n[k];
        v->tangent[k] = (float)t[k];
    }
    v->tangent[3] = (float)w;
    double du = a->weight > 0.0 ? a->dens[0] / a->weight : mean_u;
    double dv = a->weight > 0.0 ? a->dens[1] / a->weight : mean_v;
    v->uv_density[0] = (float)fmin(du, FLT_MAX);
    v->uv_density[1] = (float)fmin(dv, FLT_MAX);
}

/* MikkTSpace's rule for generated tangents: a vertex whose triangles disagree on UV0's
 * orientation (mirrored UVs meeting at one vertex, as along a mirror seam) gets a copy for the
 * triangles of the orientation with less area, so that neither side averages its tangent with
 * the other's (they point opposite ways: the sum cancels or takes one side's handedness for
 * both). The copies follow the vertices, so the triangles keep their order. uv1 (2 floats per
 * vertex, may be NULL) is copied alike into *uv1_out (the caller frees it) when anything splits. */
static nacre_result split_handedness(nacre_mesh *m, const char *label, const float *uv1, float **uv1_out,
                                     nacre_error *err)
{
    *uv1_out = NULL;
    const uint32_t nv = m->vertex_count, nf = m->index_count / 3;
    signed char *side = malloc(nf ? nf : 1);
    double *w = calloc(2 * (size_t)nv, sizeof *w);
    uint32_t *copy = malloc(sizeof *copy * (nv ? nv : 1));
    if (!side || !w || !copy) {
        free(side), free(w), free(copy);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label);
    }
    for (uint32_t f = 0; f < nf; f++) {
        const uint32_t *ix = &m->indices[3 * f];
        const nacre_vertex *v0 = &m->vertices[ix[0]], *v1 = &m->vertices[ix[1]], *v2 = &m->vertices[ix[2]];
        double e1[3], e2[3], c[3];
        tri_edges(v0, v1, v2, e1, e2, c);
        const double area2 = sqrt(dot3(c, c));
        const double det = ((double)v1->uv[0] - v0->uv[0]) * ((double)v2->uv[1] - v0->uv[1]) -
                           ((double)v2->uv[0] - v0->uv[0]) * ((double)v1->uv[1] - v0->uv[1]);
        side[f] = !(area2 > 1e-12 * (dot3(e1, e1) + dot3(e2, e2))) || !isfinite(det) || det == 0.0 ? 0
                  : det > 0.0                                                                  ? 1
                                                                                               : -1;
        if (side[f])
            for (int j = 0; j < 3; j++) w[2 * (size_t)ix[j] + (side[f] > 0)] += area2;
    }
    uint32_t added = 0;
    for (uint32_t v = 0; v < nv; v++) copy[v] = w[2 * v] > 0.0 && w[2 * v + 1] > 0.0 ? nv + added++ : UINT32_MAX;
    nacre_result res = NACRE_OK;
    if (added && (uint64_t)nv + added > UINT32_MAX / 2) {
        res = NACRE_ERR(err, NACRE_ERROR_MESH, "%s: too many vertices", label);
    } else if (added) {
        nacre_vertex *nvtx = realloc(m->vertices, sizeof *nvtx * ((size_t)nv + added));
        float *u1 = uv1 ? malloc(sizeof *u1 * 2 * ((size_t)nv + added)) : NULL;
        if (nvtx) m->vertices = nvtx;
        if (!nvtx || (uv1 && !u1)) {
            free(u1);
            res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label);
        } else {
            if (u1) memcpy(u1, uv1, sizeof *u1 * 2 * (size_t)nv);
            for (uint32_t v = 0; v < nv; v++) {
                if (copy[v] == UINT32_MAX) continue;
                m->vertices[copy[v]] = m->vertices[v];
                if (u1) u1[2 * (size_t)copy[v]] = uv1[2 * (size_t)v], u1[2 * (size_t)copy[v] + 1] = uv1[2 * (size_t)v + 1];
            }
            for (uint32_t f = 0; f < nf; f++)
                for (int j = 0; side[f] && j < 3; j++) {
                    uint32_t *ix = &m->indices[3 * f + (uint32_t)j];
                    /* the copy serves the side with less area around the vertex */
                    const bool minority_pos = w[2 * (size_t)*ix + 1] < w[2 * (size_t)*ix];
                    if (copy[*ix] != UINT32_MAX && (side[f] > 0) == minority_pos) *ix = copy[*ix];
                }
            m->vertex_count = nv + added;
            *uv1_out = u1;
        }
    }
    free(side), free(w), free(copy);
    return res;
}

static nacre_result finish_vertices(nacre_mesh *m, const char *label, bool have_normals, bool have_tangents,
                                    nacre_error *err);

/* Fills normals (unless have_normals), tangents (unless have_tangents; w always), UV density,
 * the uniform flag, bounds and the light-map UV (from uv1, 2 floats per vertex, where that is
 * unique; may add vertices). Given normals/tangents are re-normalised and orthogonalised;
 * unusable ones are replaced by computed ones. */
static nacre_result finish_mesh(nacre_mesh *m, const char *label, bool have_normals,
                                bool have_tangents, const float *uv1, nacre_error *err)
{
    const uint32_t nv = m->vertex_count;
    if (nv == 0 || m->index_count == 0 || m->index_count % 3 != 0)
        return NACRE_ERR(err, NACRE_ERROR_MESH, "%s: needs at least one triangle", label);
    for (uint32_t i = 0; i < m->index_count; i++)
        if (m->indices[i] >= nv)
            return NACRE_ERR(err, NACRE_ERROR_MESH, "%s: index %u is %u, out of range for %u vertices",
                             label, i, m->indices[i], nv);
    for (uint32_t i = 0; i < nv; i++) {
        const nacre_vertex *v = &m->vertices[i];
        if (!isfinite(v->position[0]) || !isfinite(v->position[1]) || !isfinite(v->position[2]) ||
            !isfinite(v->uv[0]) || !isfinite(v->uv[1]))
            return NACRE_ERR(err, NACRE_ERROR_MESH, "%s: vertex %u has a non-finite position or UV",
                             label, i);
    }

    float *uv1_split = NULL;
    if (!have_tangents) {
        nacre_result r = split_handedness(m, label, uv1, &uv1_split, err);
        if (r != NACRE_OK) return r;
        if (uv1_split) uv1 = uv1_split;
    }
    nacre_result res = finish_vertices(m, label, have_normals, have_tangents, err);
    if (res == NACRE_OK) res = nacre_mesh_lightmap_setup(m, uv1, err);
    free(uv1_split);
    return res;
}

/* finish_mesh's per-vertex part: normals, tangents, densities, bounds. */
static nacre_result finish_vertices(nacre_mesh *m, const char *label, bool have_normals, bool have_tangents,
                                    nacre_error *err)
{
    const uint32_t nv = m->vertex_count;
    accum *acc = calloc(nv, sizeof *acc);
    if (!acc) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label);
    tri_stats st;
    accumulate_triangles(m, acc, &st);
    if (st.valid == 0) {
        free(acc);
        if (!(st.any_area > 0.0))
            return NACRE_ERR(err, NACRE_ERROR_MESH, "%s: every triangle has zero area", label);
        return NACRE_ERR(err, NACRE_ERROR_MESH,
                         "%s: UV0 is degenerate on every triangle: nacre needs UVs to place the layers",
                         label);
    }
    const double mean_u = st.du / st.area, mean_v = st.dv / st.area;
    for (uint32_t i = 0; i < nv; i++)
        resolve_vertex(&m->vertices[i], &acc[i], have_normals, have_tangents, mean_u, mean_v);
    free(acc);

    m->uv_density_mean[0] = (float)fmin(mean_u, FLT_MAX);
    m->uv_density_mean[1] = (float)fmin(mean_v, FLT_MAX);
    m->uv_density_uniform = st.umax <= st.umin * 1.01 && st.vmax <= st.vmin * 1.01;
    for (int k = 0; k < 3; k++) {
        m->bounds_min[k] = INFINITY;
        m->bounds_max[k] = -INFINITY;
    }
    for (uint32_t i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) {
            m->bounds_min[k] = fminf(m->bounds_min[k], m->vertices[i].position[k]);
            m->bounds_max[k] = fmaxf(m->bounds_max[k], m->vertices[i].position[k]);
        }
    return NACRE_OK;
}

/* ---- built-in shapes ---- */

/* A parametric surface: position, normal and tangent (along +u) at (u, v) in [0,1]^2. */
typedef void (*surface_fn)(const void *ctx, double u, double v, double p[3], double n[3], double t[3]);

typedef struct flat_face {
    double center[3], right[3], up[3], size;
} flat_face;

/* A square facing cross(right, up); u runs along right, v runs down (against up). */
static void flat_surface(const void *ctx, double u, double v, double p[3], double n[3], double t[3])
{
    const flat_face *f = ctx;
    for (int k = 0; k < 3; k++) {
        p[k] = f->center[k] + (u - 0.5) * f->size * f->right[k] + (0.5 - v) * f->size * f->up[k];
        t[k] = f->right[k];
    }
    cross3(f->right, f->up, n);
}

enum { SPHERE_SEGS = 64, SPHERE_RINGS = 32 };
static const double SPHERE_RADIUS = 0.1;

/* Unit sphere direction at (u, v): v = 0 at +Y, u = 0.5 faces the camera (+Z) and u grows to
 * the right (+X) there, so the texture reads unmirrored from the front; the seam is at -Z. */
static void sphere_dir(double u, double v, double d[3], double t[3])
{
    double th = PI * v, ph = 2.0 * PI * u;
    d[0] = -sin(th) * sin(ph);
    d[1] = cos(th);
    d[2] = -sin(th) * cos(ph);
    /* d/du direction, well defined at the poles too */
    t[0] = -cos(ph);
    t[1] = 0.0;
    t[2] = sin(ph);
}

static void sphere_surface(const void *ctx, double u, double v, double p[3], double n[3], double t[3])
{
    (void)ctx;
    sphere_dir(u, v, n, t);
    for (int k = 0; k < 3; k++) p[k] = SPHERE_RADIUS * n[k];
}

/* The heart: a smooth, orientation-preserving deformation of the unit sphere. The top gets a
 * cleft between two lobes, the bottom narrows and stretches into a rounded tip, and the shape
 * is flattened front to back. Polynomial weights keep it smooth everywhere (no cusps). */
static void heart_deform(const double s[3], double o[3])
{
    double x = s[0], y = s[1], z = s[2];
    double wt = 0.25 * (1.0 + y) * (1.0 + y); /* 1 at the top, 0 at the bottom */
    double wb = 0.25 * (1.0 - y) * (1.0 - y); /* 1 at the bottom */
    o[0] = x * (1.15 - 0.55 * wb);
    o[1] = y - 0.45 * wt * exp(-(x * x) / (0.35 * 0.35)) - 0.25 * wb + 0.215; /* centred in y */
    o[2] = z * (0.65 - 0.15 * wb);
}

static void heart_surface(const void *ctx, double u, double v, double p[3], double n[3], double t[3])
{
    (void)ctx;
    double d[3], ts[3];
    sphere_dir(u, v, d, ts);
    heart_deform(d, p);
    /* Jacobian J of the deformation by central differences: the deformed surface's normal is
     * J^-T n (here via cofactors) and its tangent J t. */
    const double h = 1e-5;
    double J[3][3]; /* J[col][row] = d o[row] / d s[col] */
    for (int c = 0; c < 3; c++) {
        double a[3] = {d[0], d[1], d[2]}, b[3] = {d[0], d[1], d[2]}, pa[3], pb[3];
        a[c] += h, b[c] -= h;
        heart_deform(a, pa);
        heart_deform(b, pb);
        for (int r = 0; r < 3; r++) J[c][r] = (pa[r] - pb[r]) / (2.0 * h);
    }
    double cof[3][3];
    cross3(J[1], J[2], cof[0]);
    cross3(J[2], J[0], cof[1]);
    cross3(J[0], J[1], cof[2]);
    for (int r = 0; r < 3; r++) {
        n[r] = cof[0][r] * d[0] + cof[1][r] * d[1] + cof[2][r] * d[2];
        t[r] = J[0][r] * ts[0] + J[1][r] * ts[1] + J[2][r] * ts[2];
    }
    normalize3(n);
    for (int k = 0; k < 3; k++) p[k] *= SPHERE_RADIUS;
}

/* Emits a (cols+1) x (rows+1) vertex grid and its triangles (CCW from outside). With poles,
 * the first and last rows collapse to a point, so the triangle touching only the pole edge of
 * each quad is dropped. */
static void emit_grid(nacre_mesh *m, uint32_t *vi, uint32_t *ii, int cols, int rows, bool poles,
                      surface_fn fn, const void *ctx)
{
    const uint32_t base = *vi;
    for (int j = 0; j <= rows; j++)
        for (int i = 0; i <= cols; i++) {
            double u = (double)i / cols, v = (double)j / rows, p[3], n[3], t[3];
            fn(ctx, u, v, p, n, t);
            nacre_vertex *x = &m->vertices[(*vi)++];
            for (int k = 0; k < 3; k++) {
                x->position[k] = (float)p[k];
                x->normal[k] = (float)n[k];
                x->tangent[k] = (float)t[k];
            }
            x->tangent[3] = 1.0f;
            x->uv[0] = (float)u;
            x->uv[1] = (float)v;
        }
    const uint32_t stride = (uint32_t)cols + 1;
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < cols; i++) {
            uint32_t a = base + (uint32_t)j * stride + (uint32_t)i; /* (i, j) */
            uint32_t b = a + 1;                                     /* (i+1, j) */
            uint32_t c = a + stride;                                /* (i, j+1) */
            uint32_t d = c + 1;                                     /* (i+1, j+1) */
            if (!(poles && j == 0)) {
                m->indices[(*ii)++] = a, m->indices[(*ii)++] = c, m->indices[(*ii)++] = b;
            }
            if (!(poles && j == rows - 1)) {
                m->indices[(*ii)++] = b, m->indices[(*ii)++] = c, m->indices[(*ii)++] = d;
            }
        }
}

static uint32_t grid_vertices(int cols, int rows) { return (uint32_t)(cols + 1) * (uint32_t)(rows + 1); }
static uint32_t grid_indices(int cols, int rows, bool poles)
{
    return 3u * (2u * (uint32_t)cols * (uint32_t)rows - (poles ? 2u * (uint32_t)cols : 0u));
}

enum { PLANE_QUADS = 32, CUBE_QUADS = 8 };
static const double PLANE_SIZE = 0.2, CUBE_SIZE = 0.16;
/* Gutter around each cube face's atlas cell, as a fraction of the cell. */
static const double CUBE_GUTTER = 1.0 / 32.0;

static nacre_mesh *build_builtin(const char *name)
{
    nacre_mesh *m = NULL;
    uint32_t vi = 0, ii = 0;
    if (strcmp(name, "sphere") == 0 || strcmp(name, "heart") == 0) {
        bool heart = name[0] == 'h';
        m = mesh_alloc(name, grid_vertices(SPHERE_SEGS, SPHERE_RINGS),
                       grid_indices(SPHERE_SEGS, SPHERE_RINGS, true));
        if (m)
            emit_grid(m, &vi, &ii, SPHERE_SEGS, SPHERE_RINGS, true,
                      heart ? heart_surface : sphere_surface, NULL);
    } else if (strcmp(name, "plane") == 0) {
        m = mesh_alloc(name, grid_vertices(PLANE_QUADS, PLANE_QUADS),
                       grid_indices(PLANE_QUADS, PLANE_QUADS, false));
        flat_face f = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, PLANE_SIZE};
        if (m) emit_grid(m, &vi, &ii, PLANE_QUADS, PLANE_QUADS, false, flat_surface, &f);
    } else if (strcmp(name, "cube") == 0) {
        /* Each face reads unmirrored from outside with its "up" as listed. */
        static const double faces[6][2][3] = {
            {{1, 0, 0}, {0, 1, 0}},   /* +Z front */
            {{-1, 0, 0}, {0, 1, 0}},  /* -Z back */
            {{0, 0, -1}, {0, 1, 0}},  /* +X right */
            {{0, 0, 1}, {0, 1, 0}},   /* -X left */
            {{1, 0, 0}, {0, 0, -1}},  /* +Y top, up towards the back */
            {{1, 0, 0}, {0, 0, 1}},   /* -Y bottom, up towards the front */
        };
        m = mesh_alloc(name, 6 * grid_vertices(CUBE_QUADS, CUBE_QUADS),
                       6 * grid_indices(CUBE_QUADS, CUBE_QUADS, false));
        for (int fi = 0; m && fi < 6; fi++) {
            flat_face f = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, CUBE_SIZE};
            memcpy(f.right, faces[fi][0], sizeof f.right);
            memcpy(f.up, faces[fi][1], sizeof f.up);
            cross3(f.right, f.up, f.center);
            for (int k = 0; k < 3; k++) f.center[k] *= 0.5 * CUBE_SIZE;
            uint32_t first = vi;
            emit_grid(m, &vi, &ii, CUBE_QUADS, CUBE_QUADS, false, flat_surface, &f);
            /* Light maps need UVs that do not overlap: each face gets its own square cell of a
             * 3 x 2 atlas, inset by a gutter so blurs and dilation stay inside it. */
            const double cell = 1.0 / 3.0, inset = CUBE_GUTTER * cell, span = cell - 2.0 * inset;
            const double u0 = (fi % 3) * cell + inset, v0 = (fi / 3) * cell + inset;
            for (uint32_t k = first; k < vi; k++) {
                m->vertices[k].uv[0] = (float)(u0 + span * m->vertices[k].uv[0]);
                m->vertices[k].uv[1] = (float)(v0 + span * m->vertices[k].uv[1]);
            }
        }
    }
    return m;
}

nacre_result nacre_mesh_builtin_xform(const char *name, const double *xform, nacre_mesh **out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_mesh_create_builtin: out is NULL");
    *out = NULL;
    if (!nacre_mesh_is_builtin(name))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "unknown built-in mesh '%s' (use sphere, plane, cube or heart)",
                         name ? name : "(null)");
    nacre_mesh *m = build_builtin(name);
    if (!m) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory building mesh '%s'", name);
    if (xform) nacre_mesh_apply_xform(m, xform);
    nacre_result r = finish_mesh(m, name, true, true, NULL, err);
    if (r != NACRE_OK) {
        nacre_mesh_destroy(m);
        return r;
    }
    *out = m;
    return NACRE_OK;
}

nacre_result nacre_mesh_create_builtin(const char *name, nacre_mesh **out, nacre_error *err)
{
    return nacre_mesh_builtin_xform(name, NULL, out, err);
}

double nacre_mesh_area(const nacre_mesh *m)
{
    double area = 0.0;
    for (uint32_t f = 0; m && f < m->index_count / 3; f++) {
        const float *a = m->vertices[m->indices[f * 3]].position, *b = m->vertices[m->indices[f * 3 + 1]].position,
                    *c = m->vertices[m->indices[f * 3 + 2]].position;
        double e1[3], e2[3], x[3];
        for (int k = 0; k < 3; k++) e1[k] = (double)b[k] - a[k], e2[k] = (double)c[k] - a[k];
        cross3(e1, e2, x);
        area += 0.5 * sqrt(dot3(x, x));
    }
    return area;
}

/* ---- glTF files ---- */

static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

nacre_result nacre_mesh_load(const char *path, nacre_mesh **out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_mesh_load: out is NULL");
    *out = NULL;
    if (!path || !*path) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "no mesh path given");
    /* O_NONBLOCK: a FIFO opens at once (the loader then refuses it) instead of waiting. */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return NACRE_ERR(err, NACRE_ERROR_IO, "%s: cannot open the mesh file", path);
    close(fd);

    char msg[NACRE_ERROR_MESSAGE_MAX];
    nacre_io_mesh io;
    if (nacre_io_gltf_load(path, &io, msg, sizeof msg) != 0)
        return NACRE_ERR(err, NACRE_ERROR_MESH, "%s", msg);

    nacre_result r = nacre_mesh_from_io(base_name(path), path, &io, NULL, out, err);
    nacre_io_mesh_free(&io);
    return r;
}

nacre_result nacre_mesh_from_io(const char *name, const char *label, const nacre_io_mesh *io, const double *xform,
                                nacre_mesh **out, nacre_error *err)
{
    *out = NULL;
    nacre_mesh *m = mesh_alloc(name, io->vertex_count, io->index_count);
    if (!m) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label);
    for (uint32_t i = 0; i < io->vertex_count; i++) {
        nacre_vertex *v = &m->vertices[i];
        memcpy(v->position, io->positions + (size_t)i * 3, sizeof v->position);
        memcpy(v->uv, io->uvs + (size_t)i * 2, sizeof v->uv);
        if (io->normals) memcpy(v->normal, io->normals + (size_t)i * 3, sizeof v->normal);
        if (io->tangents) memcpy(v->tangent, io->tangents + (size_t)i * 4, sizeof v->tangent);
        if (io->colors) memcpy(v->color, io->colors + (size_t)i * 4, sizeof v->color);
    }
    memcpy(m->indices, io->indices, (size_t)io->index_count * sizeof *m->indices);
    if (xform) nacre_mesh_apply_xform(m, xform);
    nacre_result r = NACRE_OK;
    float *uv1 = NULL; /* TEXCOORD_1, copied when UV0's projection may split vertices */
    if (io->uv0_missing) {
        size_t bytes = (size_t)io->vertex_count * 2 * sizeof *uv1;
        if (io->uvs1 && (uv1 = malloc(bytes)) != NULL) memcpy(uv1, io->uvs1, bytes);
        r = io->uvs1 && !uv1 ? NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", label)
                             : nacre_mesh_project_uv0(m, io->uv0_missing, &uv1, label, err);
    }
    if (r == NACRE_OK)
        r = finish_mesh(m, label, io->normals != NULL, io->tangents != NULL, io->uv0_missing ? uv1 : io->uvs1, err);
    free(uv1);
    if (r != NACRE_OK) {
        nacre_mesh_destroy(m);
        return r;
    }
    *out = m;
    return NACRE_OK;
}
