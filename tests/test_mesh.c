/* Meshes: the built-in shapes, the glTF fixture, real-world glTF files (with --assets) and
 * broken glTF files written here, each of which must give a clean error. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

#include "nacre/mesh.h"
#include "testlib.h"

#define PI 3.14159265358979323846

/* ---- small helpers ---- */

static double dot3(const float *a, const float *b) { return (double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2]; }
static double len3(const float *a) { return sqrt(dot3(a, a)); }
static void cross3d(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static const char *scratch(const char *name)
{
    static char buf[4096];
    const char *bin = getenv("NACRE_BINARY_DIR");
    char dir[3072];
    snprintf(dir, sizeof dir, "%.2000s/test-scratch", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    snprintf(dir, sizeof dir, "%.2000s/test-scratch/mesh", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    snprintf(buf, sizeof buf, "%.3000s/%.1000s", dir, name);
    return buf;
}

static const char *write_file(const char *name, const void *data, size_t n)
{
    const char *path = scratch(name);
    FILE *f = fopen(path, "wb");
    if (!f) return NULL;
    if (n) fwrite(data, 1, n, f);
    fclose(f);
    return path;
}

static size_t base64(const uint8_t *d, size_t n, char *out)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t o = 0;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)d[i] << 16 | (i + 1 < n ? (uint32_t)d[i + 1] << 8 : 0) |
                     (i + 2 < n ? d[i + 2] : 0);
        out[o++] = tab[v >> 18 & 63];
        out[o++] = tab[v >> 12 & 63];
        out[o++] = i + 1 < n ? tab[v >> 6 & 63] : '=';
        out[o++] = i + 2 < n ? tab[v & 63] : '=';
    }
    out[o] = 0;
    return o;
}

/* Sends fd 2 to a file while the library runs, so a test can see that it printed nothing (the
 * engine never prints). Returns what was printed; free it. */
static int saved_stderr = -1;
static void capture_stderr(void)
{
    fflush(stderr);
    saved_stderr = dup(2);
    int fd = open(scratch("stderr_mesh.txt"), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 2), close(fd);
}
static char *release_stderr(void)
{
    fflush(stderr);
    if (saved_stderr >= 0) dup2(saved_stderr, 2), close(saved_stderr);
    saved_stderr = -1;
    char *s = calloc(1, 65536);
    FILE *f = fopen(scratch("stderr_mesh.txt"), "rb");
    if (f) {
        size_t n = fread(s, 1, 65535, f);
        s[n] = 0;
        fclose(f);
    }
    return s;
}

/* ---- checks every mesh must pass ---- */

/* Finite everything, unit normals and tangents, t orthogonal to n, w = +-1, positive finite
 * UV density, bounds that hold the positions, faces wound CCW around their normals, and the
 * tangent convention: t along +u, b = w * cross(n, t) along -v. */
/* The surface's vertices: the light-map skirts' (two per six skirt indices, appended after them;
 * nacre/mesh.h) extrapolate past the triangles and past the bounds on purpose. */
static void check_sane(const nacre_mesh *m, const char *label)
{
    CHECK_MSG(m->vertex_count > 0 && m->index_count > 0 && m->index_count % 3 == 0, "%s", label);
    int bad_finite = 0, bad_unit = 0, bad_orth = 0, bad_w = 0, bad_dens = 0, bad_bounds = 0;
    for (uint32_t i = 0; i < (m->vertex_count - nacre_mesh_skirt_vertex_count(m)); i++) {
        const nacre_vertex *v = &m->vertices[i];
        const float *fl = v->position;
        for (size_t k = 0; k < sizeof *v / sizeof(float); k++)
            if (!isfinite(fl[k])) bad_finite++;
        if (fabs(len3(v->normal) - 1.0) > 1e-5 || fabs(len3(v->tangent) - 1.0) > 1e-5) bad_unit++;
        if (fabs(dot3(v->normal, v->tangent)) > 1e-5) bad_orth++;
        if (v->tangent[3] != 1.0f && v->tangent[3] != -1.0f) bad_w++;
        if (!(v->uv_density[0] > 0.0f) || !(v->uv_density[1] > 0.0f)) bad_dens++;
        for (int k = 0; k < 3; k++)
            if (v->position[k] < m->bounds_min[k] || v->position[k] > m->bounds_max[k]) bad_bounds++;
    }
    CHECK_MSG(bad_finite == 0, "%s: %d non-finite vertex values", label, bad_finite);
    CHECK_MSG(bad_unit == 0, "%s: %d vertices with non-unit normal or tangent", label, bad_unit);
    CHECK_MSG(bad_orth == 0, "%s: %d tangents not orthogonal to the normal", label, bad_orth);
    CHECK_MSG(bad_w == 0, "%s: %d tangents with w not +-1", label, bad_w);
    CHECK_MSG(bad_dens == 0, "%s: %d vertices without a positive UV density", label, bad_dens);
    CHECK_MSG(bad_bounds == 0, "%s: %d coordinates outside the bounds", label, bad_bounds);
    CHECK_MSG(isfinite(m->uv_density_mean[0]) && m->uv_density_mean[0] > 0 &&
                  isfinite(m->uv_density_mean[1]) && m->uv_density_mean[1] > 0,
              "%s: mean density %g %g", label, m->uv_density_mean[0], m->uv_density_mean[1]);

    int bad_idx = 0, bad_wind = 0, bad_t = 0, bad_b = 0, checked = 0;
    for (uint32_t f = 0; f + 2 < m->index_count; f += 3) {
        const uint32_t *ix = &m->indices[f];
        if (ix[0] >= m->vertex_count || ix[1] >= m->vertex_count || ix[2] >= m->vertex_count) {
            bad_idx++;
            continue;
        }
        const nacre_vertex *v[3] = {&m->vertices[ix[0]], &m->vertices[ix[1]], &m->vertices[ix[2]]};
        double e1[3], e2[3], c[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = (double)v[1]->position[k] - v[0]->position[k];
            e2[k] = (double)v[2]->position[k] - v[0]->position[k];
        }
        cross3d(e1, e2, c);
        double area2 = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        double du1 = v[1]->uv[0] - v[0]->uv[0], dv1 = v[1]->uv[1] - v[0]->uv[1];
        double du2 = v[2]->uv[0] - v[0]->uv[0], dv2 = v[2]->uv[1] - v[0]->uv[1];
        double det = du1 * dv2 - du2 * dv1;
        if (area2 < 1e-12 || fabs(det) < 1e-9) continue;
        checked++;
        double T[3], B[3];
        for (int k = 0; k < 3; k++) {
            T[k] = (e1[k] * dv2 - e2[k] * dv1) / det;
            B[k] = (e2[k] * du1 - e1[k] * du2) / det;
        }
        double lt = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
        double lb = sqrt(B[0] * B[0] + B[1] * B[1] + B[2] * B[2]);
        for (int j = 0; j < 3; j++) {
            const float *n = v[j]->normal, *t = v[j]->tangent;
            if ((c[0] * n[0] + c[1] * n[1] + c[2] * n[2]) / area2 <= 0.0) bad_wind++;
            if ((T[0] * t[0] + T[1] * t[1] + T[2] * t[2]) / lt < 0.5) bad_t++;
            double nd[3] = {n[0], n[1], n[2]}, td[3] = {t[0], t[1], t[2]}, b[3];
            cross3d(nd, td, b);
            if (t[3] * (b[0] * B[0] + b[1] * B[1] + b[2] * B[2]) / lb > -0.5) bad_b++;
        }
    }
    CHECK_MSG(bad_idx == 0, "%s: %d triangles with an index out of range", label, bad_idx);
    CHECK_MSG(checked > 0, "%s: no triangle with usable UVs", label);
    CHECK_MSG(bad_wind == 0, "%s: %d vertex normals against their face's winding", label, bad_wind);
    CHECK_MSG(bad_t == 0, "%s: %d tangents not along +u", label, bad_t);
    CHECK_MSG(bad_b == 0, "%s: %d bitangents w*cross(n,t) not along -v", label, bad_b);
}

static nacre_mesh *builtin(const char *name)
{
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_create_builtin(name, &m, &err);
    CHECK_MSG(r == NACRE_OK && m, "%s: %s", name, err.message);
    if (m) check_sane(m, name);
    return m;
}

/* ---- built-in shapes ---- */

static void test_plane(void)
{
    nacre_mesh *m = builtin("plane");
    if (!m) return;
    CHECK(m->vertex_count == 33 * 33);
    CHECK(m->index_count == 32 * 32 * 6);
    CHECK(m->uv_density_uniform);
    CHECK_NEAR(m->uv_density_mean[0], 0.2, 1e-6);
    CHECK_NEAR(m->uv_density_mean[1], 0.2, 1e-6);
    int off = 0;
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        const nacre_vertex *v = &m->vertices[i];
        if (fabsf(v->uv_density[0] - 0.2f) > 1e-6f || fabsf(v->uv_density[1] - 0.2f) > 1e-6f) off++;
        if (v->normal[2] != 1.0f || v->tangent[0] != 1.0f || v->tangent[3] != 1.0f) off++;
        if (v->position[2] != 0.0f) off++;
        /* seen from +Z: u grows to the right, v grows downwards (v = 0 is the top row) */
        if (fabsf(v->position[0] - (-0.1f + 0.2f * v->uv[0])) > 1e-6f) off++;
        if (fabsf(v->position[1] - (0.1f - 0.2f * v->uv[1])) > 1e-6f) off++;
    }
    CHECK_MSG(off == 0, "plane: %d vertices off the expected layout", off);
    CHECK_NEAR(m->bounds_min[0], -0.1, 1e-6);
    CHECK_NEAR(m->bounds_max[1], 0.1, 1e-6);
    nacre_mesh_destroy(m);
}

static void test_cube(void)
{
    nacre_mesh *m = builtin("cube");
    if (!m) return;
    CHECK(m->vertex_count == 6 * 81);
    CHECK(m->index_count == 6 * 8 * 8 * 6);
    /* Faces in a 3 x 2 atlas of square cells, each inset by 1/32 of a cell. */
    const double cell = 1.0 / 3.0, inset = cell / 32.0, span = cell - 2.0 * inset, dens = 0.16 / span;
    CHECK(m->uv_density_uniform);
    CHECK_NEAR(m->uv_density_mean[0], dens, 1e-5);
    CHECK_NEAR(m->uv_density_mean[1], dens, 1e-5);
    int off = 0, corners = 0;
    bool used[3][2] = {{false}};
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        const nacre_vertex *v = &m->vertices[i];
        if (fabs(v->uv_density[0] - dens) > 1e-4 || fabs(v->uv_density[1] - dens) > 1e-4) off++;
        /* flat faces: the normal is an axis and the face lies at 0.08 m along it */
        if (fabs(fabs(v->normal[0]) + fabs(v->normal[1]) + fabs(v->normal[2]) - 1.0) > 1e-6) off++;
        if (fabs(dot3(v->position, v->normal) - 0.08) > 1e-6) off++;
        if (v->tangent[3] != 1.0f) off++; /* every face reads unmirrored from outside */
        int cu = (int)(v->uv[0] / cell), cv = (int)(v->uv[1] / cell);
        if (cu < 0 || cu > 2 || cv < 0 || cv > 1) { off++; continue; }
        used[cu][cv] = true;
        double fu = (v->uv[0] - cu * cell - inset) / span, fv = (v->uv[1] - cv * cell - inset) / span;
        if (fu < -1e-5 || fu > 1 + 1e-5 || fv < -1e-5 || fv > 1 + 1e-5) off++; /* inside its cell */
        if ((fabs(fu) < 1e-5 || fabs(fu - 1) < 1e-5) && (fabs(fv) < 1e-5 || fabs(fv - 1) < 1e-5)) corners++;
    }
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 2; b++) CHECK_MSG(used[a][b], "cube: atlas cell %d,%d unused", a, b);
    CHECK_MSG(off == 0, "cube: %d vertices off the expected layout", off);
    CHECK(corners == 24); /* 4 UV corners per face: the faces do not share vertices (UV seams) */
    for (int k = 0; k < 3; k++) {
        CHECK_NEAR(m->bounds_min[k], -0.08, 1e-6);
        CHECK_NEAR(m->bounds_max[k], 0.08, 1e-6);
    }
    nacre_mesh_destroy(m);
}

static void test_sphere(void)
{
    nacre_mesh *m = builtin("sphere");
    if (!m) return;
    CHECK(m->vertex_count == 65 * 33);
    CHECK(m->index_count == 3 * (2 * 64 * 32 - 2 * 64));
    CHECK(!m->uv_density_uniform);
    /* area-weighted mean of 2 pi r sin(theta) over the sphere = pi^2 r / 2; along v: pi r */
    CHECK_NEAR(m->uv_density_mean[0], PI * PI * 0.1 / 2, 0.01 * PI * PI * 0.1 / 2);
    CHECK_NEAR(m->uv_density_mean[1], PI * 0.1, 0.01 * PI * 0.1);
    int off = 0, equator = 0, front = 0;
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        const nacre_vertex *v = &m->vertices[i];
        if (fabs(len3(v->position) - 0.1) > 1e-6) off++;
        if (dot3(v->position, v->normal) < 0.1 * (1 - 1e-6)) off++; /* normal = radial */
        if (v->uv[1] > 0.05f && v->uv[1] < 0.95f && fabs(v->uv_density[1] - PI * 0.1) > 0.01 * PI * 0.1) off++;
        if (v->uv[1] == 0.5f) {
            equator++;
            if (fabs(v->uv_density[0] - 2 * PI * 0.1) > 0.01 * 2 * PI * 0.1) off++;
            if (fabs(v->position[1]) > 1e-6) off++;
        }
        if (v->uv[0] == 0.5f && v->uv[1] == 0.5f) {
            /* the point facing the camera: +Z, tangent +X, unmirrored */
            front++;
            CHECK_NEAR(v->position[2], 0.1, 1e-6);
            CHECK_NEAR(v->tangent[0], 1.0, 1e-6);
            CHECK(v->tangent[3] == 1.0f);
        }
    }
    CHECK_MSG(off == 0, "sphere: %d vertices off the expected layout", off);
    CHECK(equator == 65);
    CHECK(front == 1);
    CHECK_NEAR(m->bounds_max[1], 0.1, 1e-6);
    CHECK_NEAR(m->bounds_min[1], -0.1, 1e-6);
    nacre_mesh_destroy(m);
}

static void test_heart(void)
{
    nacre_mesh *m = builtin("heart");
    if (!m) return;
    CHECK(m->vertex_count == 65 * 33);
    CHECK(!m->uv_density_uniform);
    double ymax = -1, ymax_mid = -1, ymin = 1, ymin_x = 1;
    double cx = 0.5 * (m->bounds_min[0] + m->bounds_max[0]);
    double cy = 0.5 * (m->bounds_min[1] + m->bounds_max[1]);
    double cz = 0.5 * (m->bounds_min[2] + m->bounds_max[2]);
    int inward = 0;
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        const nacre_vertex *v = &m->vertices[i];
        double x = v->position[0], y = v->position[1];
        if (y > ymax) ymax = y;
        if (fabs(x) < 0.005 && y > ymax_mid) ymax_mid = y;
        if (y < ymin) ymin = y, ymin_x = x;
        double d[3] = {x - cx, y - cy, v->position[2] - cz};
        if (d[0] * v->normal[0] + d[1] * v->normal[1] + d[2] * v->normal[2] <= 0) inward++;
    }
    /* heart-like: a cleft at the top centre between two higher lobes, the tip at the bottom centre */
    CHECK_MSG(ymax_mid < ymax - 0.01, "heart: centre top %g, lobes %g", ymax_mid, ymax);
    CHECK_MSG(fabs(ymin_x) < 1e-6, "heart: lowest point at x = %g", ymin_x);
    CHECK_MSG(inward == 0, "heart: %d normals point inwards", inward);
    /* about the sphere's size, flatter front to back, centred */
    double w = m->bounds_max[0] - m->bounds_min[0], h = m->bounds_max[1] - m->bounds_min[1];
    double dz = m->bounds_max[2] - m->bounds_min[2];
    CHECK_MSG(w > 0.17 && w < 0.23 && h > 0.17 && h < 0.23 && dz < 0.8 * w, "heart: %g x %g x %g", w, h, dz);
    CHECK_NEAR(cy, 0.0, 0.005);
    /* the seam column duplicates column 0: same positions and normals, so no visible seam */
    int seam = 0;
    for (uint32_t j = 0; j < 33; j++) {
        const nacre_vertex *a = &m->vertices[j * 65], *b = &m->vertices[j * 65 + 64];
        for (int k = 0; k < 3; k++)
            if (fabsf(a->position[k] - b->position[k]) > 1e-6f || fabsf(a->normal[k] - b->normal[k]) > 1e-4f) seam++;
    }
    CHECK_MSG(seam == 0, "heart: %d seam mismatches", seam);
    nacre_mesh_destroy(m);
}

static void test_builtin_api(void)
{
    CHECK(nacre_mesh_is_builtin("sphere") && nacre_mesh_is_builtin("plane"));
    CHECK(nacre_mesh_is_builtin("cube") && nacre_mesh_is_builtin("heart"));
    CHECK(!nacre_mesh_is_builtin("teapot") && !nacre_mesh_is_builtin(NULL) && !nacre_mesh_is_builtin(""));
    nacre_mesh *m = (nacre_mesh *)1;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("teapot", &m, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(m == NULL);
    CHECK_STR_CONTAINS(err.message, "teapot");
    nacre_mesh_destroy(NULL);
}

/* ---- the committed fixture ---- */

static void test_fixture(void)
{
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    const char *path = nt_src("tests/data/fixture.gltf");
    nacre_result r = nacre_mesh_load(path, &m, &err);
    CHECK_MSG(r == NACRE_OK, "%s", err.message);
    if (!m) return;
    check_sane(m, "fixture");
    CHECK(m->vertex_count == 33 * 17);
    CHECK(m->index_count == 32 * 16 * 6);
    CHECK_STR_CONTAINS(m->name, "fixture.gltf");
    /* After the node transforms: ring radius 0.06 around +Y through (0, 0.02, 0), tube 0.025. */
    const double R = 0.06, rt = 0.025, cy = 0.02;
    CHECK_NEAR(m->bounds_max[0], R + rt, 1e-6);
    CHECK_NEAR(m->bounds_min[2], -(R + rt), 1e-6);
    CHECK_NEAR(m->bounds_max[1], cy + rt, 1e-6);
    CHECK_NEAR(m->bounds_min[1], cy - rt, 1e-6);
    CHECK(!m->uv_density_uniform);
    /* along u, 2 pi (R + r cos psi): area-weighted mean 2 pi (R^2 + r^2/2) / R; along v, 2 pi r */
    CHECK_NEAR(m->uv_density_mean[0], 2 * PI * (R * R + rt * rt / 2) / R, 0.01 * 2 * PI * R);
    CHECK_NEAR(m->uv_density_mean[1], 2 * PI * rt, 0.01 * 2 * PI * rt);
    int bad_n = 0, bad_t = 0, bad_du = 0, bad_r = 0;
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        const nacre_vertex *v = &m->vertices[i];
        double q[3] = {v->position[0], v->position[1] - cy, v->position[2]};
        double rho = sqrt(q[0] * q[0] + q[2] * q[2]);
        double core[3] = {q[0] / rho * R, 0, q[2] / rho * R};
        double o[3] = {q[0] - core[0], q[1] - core[1], q[2] - core[2]};
        double lo = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
        if (fabs(lo - rt) > 1e-5) bad_r++;
        /* the normal, transformed from the file, points away from the tube's core */
        if ((o[0] * v->normal[0] + o[1] * v->normal[1] + o[2] * v->normal[2]) / lo < 0.9999) bad_n++;
        /* the generated tangent follows the ring (+u): along cross(+Y, q) */
        double t[3] = {q[2] / rho, 0, -q[0] / rho};
        if (t[0] * v->tangent[0] + t[2] * v->tangent[2] < 0.99) bad_t++;
        /* one-sided neighbourhoods at the u seam put those vertices up to ~7% off on this
         * coarse tube; a wrong scale or axis would be off by far more */
        if (fabs(v->uv_density[0] - 2 * PI * rho) > 0.08 * 2 * PI * rho) bad_du++;
    }
    CHECK_MSG(bad_r == 0, "fixture: %d vertices off the tube", bad_r);
    CHECK_MSG(bad_n == 0, "fixture: %d normals not radial to the tube", bad_n);
    CHECK_MSG(bad_t == 0, "fixture: %d tangents not along the ring", bad_t);
    CHECK_MSG(bad_du == 0, "fixture: %d u densities not 2 pi rho", bad_du);
    nacre_mesh_destroy(m);
}

/* ---- glTF files written here: a 0.1 m quad in XY, variously broken ---- */

typedef struct quad_opts {
    const char *name;     /* file name in the scratch dir (.gltf or .glb) */
    int no_uv, no_normals, nan_position, uv_unorm16, idx_u8, no_indices, zero_uv, points;
    uint32_t bad_index;   /* nonzero: the last index */
    const char *node;     /* extra JSON members for the node */
    const char *ext_bin;  /* external buffer file name; NULL: embedded */
    int write_bin;        /* with ext_bin: write the file (else it is missing) */
    long bin_cut;         /* bytes cut off the external file */
    long view_grow;       /* bytes added to the index bufferView's length */
    long glb_len_delta;   /* added to a .glb header's length field */
    int interleave;       /* position and normal share one bufferView */
    int stride;           /* with interleave: byteStride (0: 24) */
    long buf_len_delta;   /* added to the buffer's byteLength */
} quad_opts;

static const char *write_quad(const quad_opts *o)
{
    static const float P[6][3] = {{-0.05f, -0.05f, 0}, {0.05f, -0.05f, 0}, {0.05f, 0.05f, 0},
                                  {-0.05f, -0.05f, 0}, {0.05f, 0.05f, 0},  {-0.05f, 0.05f, 0}};
    static const float UV[6][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 1}, {1, 0}, {0, 0}};
    static const uint32_t IDX[6] = {0, 1, 2, 0, 2, 5};
    const int nv = o->no_indices ? 6 : 4;
    /* indexed: vertices 0,1,2,5 of the list above */
    static const int pick[6] = {0, 1, 2, 5, 3, 4};
    uint8_t bin[1024];
    size_t off = 0;
    /* positions then normals, or interleaved position+normal with a 24-byte stride */
    const size_t step = o->interleave ? 24 : 12;
    size_t pos_off = 0, nrm_off = o->interleave ? 12 : (size_t)nv * 12;
    for (int i = 0; i < nv; i++) {
        float p[3], n[3] = {0, 0, 1};
        memcpy(p, P[o->no_indices ? i : pick[i]], sizeof p);
        if (o->nan_position && i == 1) p[1] = NAN;
        memcpy(bin + pos_off + (size_t)i * step, p, 12);
        memcpy(bin + nrm_off + (size_t)i * step, n, 12);
    }
    off = (size_t)nv * 24;
    size_t uv_off = off;
    for (int i = 0; i < nv; i++) {
        const float *uv = UV[o->no_indices ? i : pick[i]];
        float z[2] = {0, 0};
        if (o->zero_uv) uv = z;
        if (o->uv_unorm16) {
            uint16_t q[2] = {(uint16_t)lrintf(uv[0] * 65535), (uint16_t)lrintf(uv[1] * 65535)};
            memcpy(bin + off, q, 4), off += 4;
        } else {
            memcpy(bin + off, uv, 8), off += 8;
        }
    }
    /* the index data is always there; no_indices only leaves it unreferenced */
    size_t idx_off = off, idx_len = 0;
    {
        for (int i = 0; i < 6; i++) {
            uint32_t ix = IDX[i] == 5 ? 3 : IDX[i];
            if (i == 5 && o->bad_index) ix = o->bad_index;
            if (o->idx_u8) bin[off++] = (uint8_t)ix;
            else memcpy(bin + off, &ix, 4), off += 4;
        }
        idx_len = off - idx_off;
        while (off % 4) bin[off++] = 0;
    }
    const size_t total = off;

    const int glb = strstr(o->name, ".glb") != NULL;
    char uri[2048] = "";
    if (o->ext_bin) {
        snprintf(uri, sizeof uri, ", \"uri\": \"%s\"", o->ext_bin);
        if (o->write_bin) write_file(o->ext_bin, bin, total - (size_t)o->bin_cut);
    } else if (!glb) {
        char b64[1500];
        base64(bin, total, b64);
        snprintf(uri, sizeof uri, ", \"uri\": \"data:application/octet-stream;base64,%s\"", b64);
    }
    char attrs[256];
    snprintf(attrs, sizeof attrs, "\"POSITION\": 0%s%s", o->no_normals ? "" : ", \"NORMAL\": 1",
             o->no_uv ? "" : ", \"TEXCOORD_0\": 2");
    char prim_extra[64] = "";
    if (!o->no_indices) snprintf(prim_extra, sizeof prim_extra, ", \"indices\": 3");
    if (o->points) strcat(prim_extra, ", \"mode\": 0");
    char stride_json[64] = "";
    if (o->interleave) snprintf(stride_json, sizeof stride_json, ", \"byteStride\": %d", o->stride ? o->stride : 24);
    char json[8192];
    int n = snprintf(json, sizeof json,
        "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0]}],"
        " \"nodes\": [{\"mesh\": 0%s%s}],"
        " \"meshes\": [{\"primitives\": [{\"attributes\": {%s}%s}]}],"
        " \"accessors\": ["
        "{\"bufferView\": 0, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC3\"},"
        "{\"bufferView\": %d, \"byteOffset\": %d, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC3\"},"
        "{\"bufferView\": 2, \"componentType\": %d, \"normalized\": %s, \"count\": %d, \"type\": \"VEC2\"},"
        "{\"bufferView\": 3, \"componentType\": %d, \"count\": 6, \"type\": \"SCALAR\"}],"
        " \"bufferViews\": ["
        "{\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu%s},"
        "{\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu},"
        "{\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu},"
        "{\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu}],"
        " \"buffers\": [{\"byteLength\": %zu%s}]}",
        o->node ? ", " : "", o->node ? o->node : "", attrs, prim_extra, nv,
        o->interleave ? 0 : 1, o->interleave ? 12 : 0, nv,
        o->uv_unorm16 ? 5123 : 5126, o->uv_unorm16 ? "true" : "false", nv,
        o->idx_u8 ? 5121 : 5125, pos_off, (size_t)nv * step, stride_json, nrm_off, (size_t)nv * 12, uv_off,
        idx_off - uv_off, idx_off, idx_len + (size_t)o->view_grow, total + (size_t)o->buf_len_delta, uri);
    if (n <= 0 || (size_t)n >= sizeof json) return NULL;
    if (!glb) return write_file(o->name, json, (size_t)n);

    /* GLB: header, JSON chunk padded with spaces, BIN chunk padded with zeros */
    static uint8_t g[16384];
    size_t jl = (size_t)n, jpad = (4 - jl % 4) % 4, bl = total;
    uint32_t len = (uint32_t)(12 + 8 + jl + jpad + 8 + bl), v2 = 2;
    uint32_t hl = (uint32_t)((long)len + o->glb_len_delta);
    uint32_t cj = (uint32_t)(jl + jpad), cb = (uint32_t)bl;
    size_t p = 0;
    memcpy(g + p, "glTF", 4), p += 4;
    memcpy(g + p, &v2, 4), p += 4;
    memcpy(g + p, &hl, 4), p += 4;
    memcpy(g + p, &cj, 4), p += 4;
    memcpy(g + p, "JSON", 4), p += 4;
    memcpy(g + p, json, jl), p += jl;
    memset(g + p, ' ', jpad), p += jpad;
    memcpy(g + p, &cb, 4), p += 4;
    memcpy(g + p, "BIN\0", 4), p += 4;
    memcpy(g + p, bin, bl), p += bl;
    return write_file(o->name, g, p);
}

/* Loads o's file and expects failure with code and a message holding `needle` and the path. */
static void expect_fail(const quad_opts *o, nacre_result code, const char *needle)
{
    const char *path = write_quad(o);
    CHECK_MSG(path != NULL, "%s: could not write", o->name);
    if (!path) return;
    char p[4096];
    snprintf(p, sizeof p, "%s", path);
    nacre_mesh *m = (nacre_mesh *)1;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_load(p, &m, &err);
    CHECK_MSG(r == code, "%s: got %d (%s), want %d", o->name, r, err.message, code);
    CHECK(m == NULL);
    CHECK_STR_CONTAINS(err.message, o->name);
    if (needle) CHECK_STR_CONTAINS(err.message, needle);
    if (r == NACRE_OK && m != (nacre_mesh *)1) nacre_mesh_destroy(m);
}

static nacre_mesh *expect_load(const quad_opts *o)
{
    const char *path = write_quad(o);
    CHECK(path != NULL);
    if (!path) return NULL;
    char p[4096];
    snprintf(p, sizeof p, "%s", path);
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_load(p, &m, &err);
    CHECK_MSG(r == NACRE_OK && m, "%s: %s", o->name, err.message);
    if (m) check_sane(m, o->name);
    return m;
}

static void test_gltf_variants(void)
{
    nacre_mesh *m = expect_load(&(quad_opts){.name = "quad.gltf"});
    if (m) {
        CHECK(m->vertex_count == 4 && m->index_count == 6);
        CHECK(m->uv_density_uniform);
        CHECK_NEAR(m->uv_density_mean[0], 0.1, 1e-6);
        CHECK_NEAR(m->vertices[0].tangent[3], 1.0, 0);
        nacre_mesh_destroy(m);
    }
    /* u8 indices and normalised u16 UVs are allowed */
    m = expect_load(&(quad_opts){.name = "quad_u8_unorm.gltf", .idx_u8 = 1, .uv_unorm16 = 1});
    if (m) {
        CHECK_NEAR(m->vertices[0].uv[1], 1.0, 1e-6);
        CHECK_NEAR(m->vertices[1].uv[0], 1.0, 1e-6);
        CHECK_NEAR(m->uv_density_mean[1], 0.1, 1e-5);
        nacre_mesh_destroy(m);
    }
    /* no indices: implicit triangle list; no normals: computed */
    m = expect_load(&(quad_opts){.name = "quad_noidx.gltf", .no_indices = 1, .no_normals = 1});
    if (m) {
        CHECK(m->vertex_count == 6 && m->index_count == 6);
        CHECK_NEAR(m->vertices[0].normal[2], 1.0, 1e-6);
        nacre_mesh_destroy(m);
    }
    /* a shear z += x: normals go through the inverse transpose, (0,0,1) -> (-1,0,1)/sqrt 2 */
    m = expect_load(&(quad_opts){.name = "quad_shear.gltf",
                                 .node = "\"matrix\": [1,0,1,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]"});
    if (m) {
        CHECK_NEAR(m->vertices[0].normal[0], -sqrt(0.5), 1e-6);
        CHECK_NEAR(m->vertices[0].normal[2], sqrt(0.5), 1e-6);
        CHECK_NEAR(m->bounds_max[2], 0.05, 1e-6);
        CHECK_NEAR(m->uv_density_mean[0], 0.1 * sqrt(2.0), 1e-6);
        nacre_mesh_destroy(m);
    }
    /* a mirror x -> -x: winding is swapped to stay CCW (check_sane), and the UVs now read
     * mirrored, so the handedness flips */
    m = expect_load(&(quad_opts){.name = "quad_mirror.gltf", .node = "\"scale\": [-1, 1, 1]"});
    if (m) {
        CHECK_NEAR(m->vertices[0].normal[2], 1.0, 1e-6);
        CHECK_NEAR(m->vertices[0].tangent[0], -1.0, 1e-6);
        CHECK_NEAR(m->vertices[0].tangent[3], -1.0, 0);
        nacre_mesh_destroy(m);
    }
    /* TRS: translate then rotate 90 degrees about Z, scale 2 */
    m = expect_load(&(quad_opts){.name = "quad_trs.gltf",
        .node = "\"translation\": [1, 2, 3], \"rotation\": [0, 0, 0.70710678, 0.70710678], \"scale\": [2, 2, 2]"});
    if (m) {
        CHECK_NEAR(m->bounds_min[0], 0.9, 1e-6);
        CHECK_NEAR(m->bounds_max[1], 2.1, 1e-6);
        CHECK_NEAR(m->bounds_max[2], 3.0, 1e-6);
        CHECK_NEAR(m->uv_density_mean[0], 0.2, 1e-6);
        CHECK_NEAR(m->vertices[0].tangent[1], 1.0, 1e-6); /* +X turned to +Y */
        nacre_mesh_destroy(m);
    }
    /* interleaved position + normal: the stride is honoured */
    m = expect_load(&(quad_opts){.name = "quad_interleaved.gltf", .interleave = 1});
    if (m) {
        CHECK_NEAR(m->vertices[2].position[0], 0.05, 1e-7);
        CHECK_NEAR(m->vertices[2].position[1], 0.05, 1e-7);
        CHECK_NEAR(m->vertices[3].position[0], -0.05, 1e-7);
        nacre_mesh_destroy(m);
    }
    /* a .glb that is fine */
    m = expect_load(&(quad_opts){.name = "quad.glb"});
    if (m) {
        CHECK(m->vertex_count == 4);
        nacre_mesh_destroy(m);
    }
    /* external buffer present */
    m = expect_load(&(quad_opts){.name = "quad_ext.gltf", .ext_bin = "quad_ext.bin", .write_bin = 1});
    nacre_mesh_destroy(m);
}

static void test_gltf_broken(void)
{
    expect_fail(&(quad_opts){.name = "bad_index.gltf", .bad_index = 7}, NACRE_ERROR_MESH, "out of range");
    expect_fail(&(quad_opts){.name = "bad_index_u8.gltf", .bad_index = 200, .idx_u8 = 1}, NACRE_ERROR_MESH,
                "out of range");
    expect_fail(&(quad_opts){.name = "nan_pos.gltf", .nan_position = 1}, NACRE_ERROR_MESH, "finite");
    expect_fail(&(quad_opts){.name = "missing_bin.gltf", .ext_bin = "no_such_buffer.bin"}, NACRE_ERROR_MESH,
                NULL);
    expect_fail(&(quad_opts){.name = "short_bin.gltf", .ext_bin = "short.bin", .write_bin = 1, .bin_cut = 20},
                NACRE_ERROR_MESH, NULL);
    expect_fail(&(quad_opts){.name = "short_data_uri.gltf", .buf_len_delta = 100}, NACRE_ERROR_MESH, "base64,...");
    expect_fail(&(quad_opts){.name = "view_past_end.gltf", .view_grow = 64}, NACRE_ERROR_MESH, "past the end");
    expect_fail(&(quad_opts){.name = "small_stride.gltf", .interleave = 1, .stride = 8}, NACRE_ERROR_MESH,
                "byteStride");
    expect_fail(&(quad_opts){.name = "zero_uv.gltf", .zero_uv = 1}, NACRE_ERROR_MESH, "degenerate");
    expect_fail(&(quad_opts){.name = "points.gltf", .points = 1}, NACRE_ERROR_MESH, "no triangles");
    expect_fail(&(quad_opts){.name = "long.glb", .glb_len_delta = 100}, NACRE_ERROR_MESH, "header says");
    expect_fail(&(quad_opts){.name = "short.glb", .glb_len_delta = -8}, NACRE_ERROR_MESH, "header says");

    struct { const char *name, *text, *needle; } raw[] = {
        {"not_gltf.gltf", "this is not a glTF file at all\n", "not a valid glTF"},
        {"not_json_obj.gltf", "[1, 2, 3]", NULL},
        {"no_asset.gltf", "{\"meshes\": []}", NULL},
        {"empty_scene.gltf", "{\"asset\": {\"version\": \"2.0\"}}", "no triangles"},
        {"not_glb.glb", "PK\003\004 this is a zip file, not a binary glTF", "magic"},
        {"tiny.glb", "glTF", "too short"},
        {"mesh.obj", "v 0 0 0\n", ".gltf or .glb"},
        {"empty.gltf", "", "empty"},
    };
    for (size_t i = 0; i < sizeof raw / sizeof raw[0]; i++) {
        const char *path = write_file(raw[i].name, raw[i].text, strlen(raw[i].text));
        char p[4096];
        snprintf(p, sizeof p, "%s", path ? path : "");
        nacre_mesh *m = (nacre_mesh *)1;
        nacre_error err = {0};
        nacre_result r = nacre_mesh_load(p, &m, &err);
        CHECK_MSG(r == NACRE_ERROR_MESH, "%s: got %d (%s)", raw[i].name, r, err.message);
        CHECK(m == NULL);
        CHECK_STR_CONTAINS(err.message, raw[i].name);
        if (raw[i].needle) CHECK_STR_CONTAINS(err.message, raw[i].needle);
    }

    nacre_mesh *m = (nacre_mesh *)1;
    nacre_error err = {0};
    CHECK(nacre_mesh_load(scratch("does_not_exist.gltf"), &m, &err) == NACRE_ERROR_IO);
    CHECK(m == NULL);
    CHECK_STR_CONTAINS(err.message, "does_not_exist.gltf");
    CHECK(nacre_mesh_load(NULL, &m, &err) == NACRE_ERROR_INVALID_ARGUMENT);
}

/* ---- real-world files from ../shared/assets ---- */

static int test_assets(void)
{
    const char *root = getenv("NACRE_SHARED_ASSETS");
    char cube[4096], box[4096];
    snprintf(cube, sizeof cube, "%s/gltf/Cube/Cube.gltf", root ? root : "../shared/assets");
    snprintf(box, sizeof box, "%s/gltf/box01.glb", root ? root : "../shared/assets");
    struct stat st;
    if (stat(cube, &st) != 0 || stat(box, &st) != 0) {
        printf("shared assets not found (%s): skipping\n", cube);
        return 77;
    }
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    /* Khronos "Cube": 2 m, external .bin, its own tangents (kept in xyz; w re-derived) */
    CHECK_MSG(nacre_mesh_load(cube, &m, &err) == NACRE_OK, "%s", err.message);
    if (m) {
        check_sane(m, "Cube.gltf");
        CHECK((m->vertex_count - nacre_mesh_skirt_vertex_count(m)) == 36 && m->index_count == 36);
        for (int k = 0; k < 3; k++) {
            CHECK_NEAR(m->bounds_min[k], -1.0, 1e-5);
            CHECK_NEAR(m->bounds_max[k], 1.0, 1e-5);
        }
        nacre_mesh_destroy(m);
        m = NULL;
    }
    /* box01.glb: binary, embedded BIN chunk, no tangents */
    CHECK_MSG(nacre_mesh_load(box, &m, &err) == NACRE_OK, "%s", err.message);
    if (m) {
        check_sane(m, "box01.glb");
        CHECK((m->vertex_count - nacre_mesh_skirt_vertex_count(m)) == 32 && m->index_count == 36);
        CHECK_NEAR(m->bounds_max[0], 0.5, 1e-6);
        CHECK_NEAR(m->bounds_min[1], -0.5, 1e-6);
        nacre_mesh_destroy(m);
    }
    return 0;
}

/* MikkTSpace's rule for generated tangents: every triangle corner's handedness (tangent w, the
 * bitangent along -v) is its triangle's own, so a mirror seam, where triangles of both UV
 * orientations meet, splits its vertices instead of averaging opposite tangents. Counts the
 * corners against it; `flipped` gets how many triangles of the minority orientation the mesh has. */
static uint32_t handedness_mismatches(const nacre_mesh *m, uint32_t *flipped)
{
    uint32_t bad = 0, neg = 0, pos = 0;
    for (uint32_t f = 0; f + 2 < m->index_count; f += 3) {
        const nacre_vertex *v[3] = {&m->vertices[m->indices[f]], &m->vertices[m->indices[f + 1]],
                                    &m->vertices[m->indices[f + 2]]};
        double e1[3], e2[3], n[3];
        for (int k = 0; k < 3; k++) e1[k] = (double)v[1]->position[k] - v[0]->position[k];
        for (int k = 0; k < 3; k++) e2[k] = (double)v[2]->position[k] - v[0]->position[k];
        cross3d(e1, e2, n);
        double du1 = (double)v[1]->uv[0] - v[0]->uv[0], dv1 = (double)v[1]->uv[1] - v[0]->uv[1];
        double du2 = (double)v[2]->uv[0] - v[0]->uv[0], dv2 = (double)v[2]->uv[1] - v[0]->uv[1];
        double det = du1 * dv2 - du2 * dv1;
        if (!(fabs(det) > 1e-12) || !(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 1e-24)) continue;
        /* dP/dv from the UV Jacobian; the bitangent w cross(n, t) must point along -v */
        double B[3], T[3], nt[3];
        for (int k = 0; k < 3; k++) B[k] = (du1 * e2[k] - du2 * e1[k]) / det, T[k] = (dv2 * e1[k] - dv1 * e2[k]) / det;
        cross3d(n, T, nt);
        const float want = nt[0] * B[0] + nt[1] * B[1] + nt[2] * B[2] > 0 ? -1.0f : 1.0f;
        if (want < 0) neg++;
        else pos++;
        for (int j = 0; j < 3; j++) bad += v[j]->tangent[3] != want;
    }
    *flipped = neg < pos ? neg : pos;
    return bad;
}

static void test_tangent_handedness(void)
{
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    /* the mirrored sphere: its halves' UV0 mirrored onto one another, meeting at the seam */
    CHECK_MSG(nacre_mesh_load(nt_src("tests/data/lm_mirrored.gltf"), &m, &err) == NACRE_OK, "%s", err.message);
    if (!m) return;
    uint32_t flipped = 0, bad = handedness_mismatches(m, &flipped);
    printf("lm_mirrored: %u triangles of the other orientation, %u corners off their triangle's handedness\n", flipped,
           bad);
    CHECK_MSG(flipped > 100, "the fixture has %u mirrored triangles", flipped);
    CHECK_MSG(bad == 0, "%u triangle corners take a tangent of the other handedness", bad);
    /* the triangles' own vertices (the light-map skirts' extrapolate theirs) */
    for (uint32_t i = 0; i < m->index_count; i++) CHECK_NEAR(len3(m->vertices[m->indices[i]].tangent), 1.0, 1e-4);
    nacre_mesh_destroy(m);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_mesh");
    if (argc > 1 && strcmp(argv[1], "--assets") == 0) {
        int rc = 0;
        NT_CASE("test_assets", rc = test_assets());
        if (rc == 77) return 77;
        return nt_finish("test_mesh_assets");
    }
    NT_RUN(test_builtin_api);
    NT_RUN(test_plane);
    NT_RUN(test_cube);
    NT_RUN(test_sphere);
    NT_RUN(test_heart);
    NT_RUN(test_fixture);
    NT_RUN(test_tangent_handedness);
    capture_stderr();
    NT_RUN(test_gltf_variants);
    NT_RUN(test_gltf_broken);
    char *printed = release_stderr();
    CHECK_MSG(printed[0] == 0, "something printed to stderr while loading glTF files:\n%s", printed);
    free(printed);
    return nt_finish("test_mesh");
}
