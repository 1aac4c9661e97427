/* Writes the glTF test fixtures of tests/data.
 *
 * fixture.gltf: a torus with positions, normals and UV0 but no tangents (so
 * the loader must generate them), in one embedded base64 buffer, under a two-node hierarchy
 * (translation on the parent; rotation and scale on the child) so node transforms are
 * exercised. u runs around the ring and v around the tube, so the metres per UV unit along u
 * vary with the distance from the axis: the UV density is not uniform.
 *
 * The mesh is authored at twice its final size with its axis along +Z; the child node halves it
 * and turns the axis to +Y, the parent lifts it by 0.02 m. Final shape: ring radius 0.06 m,
 * tube radius 0.025 m, centred at (0, 0.02, 0), axis +Y.
 *
 * The light-map UV fixtures (lm_*.gltf, tests/test_lightmap_uv.c): meshes whose UV0 cannot hold
 * light maps as it is, about 0.1 m across like the built-in shapes, one node without transform:
 *   lm_mirrored.gltf  a sphere whose two halves (x < 0, x > 0) map mirrored onto the same UV0
 *                     texels; the seam vertices are shared by both halves (as exported models do)
 *   lm_stacked.gltf   two spheres of different sizes whose UV0 both cover the whole unit square,
 *                     the smaller one turned half a turn, so the same texel faces two ways
 *   lm_tiled.gltf     a torus with tiled UV0: u in [0, 4], v in [-1, 1], unique but outside [0,1]
 *   lm_uv1.gltf       the mirrored sphere with a unique TEXCOORD_1 (the sphere's own lat-long)
 *   lm_folded.gltf    a two-turn helical ribbon whose UV0 annulus winds twice over itself, one
 *                     island with one orientation: no unique light-map UV can be cut from it
 *
 * usage: gen_fixture OUT.gltf
 *        gen_fixture --lightmap-uv DIR */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
enum { SEG_U = 32, SEG_V = 16, NV = (SEG_U + 1) * (SEG_V + 1), NI = SEG_U * SEG_V * 6 };
static const double RING = 0.12, TUBE = 0.05; /* authored; the node scale halves them */

static void put_f32(uint8_t *p, float f) { memcpy(p, &f, 4); } /* glTF is little-endian, so are we */

static void base64(FILE *f, const uint8_t *d, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)d[i] << 16 | (i + 1 < n ? (uint32_t)d[i + 1] << 8 : 0) |
                     (i + 2 < n ? d[i + 2] : 0);
        fputc(tab[v >> 18 & 63], f);
        fputc(tab[v >> 12 & 63], f);
        fputc(i + 1 < n ? tab[v >> 6 & 63] : '=', f);
        fputc(i + 2 < n ? tab[v & 63] : '=', f);
    }
}

/* ---- light-map UV fixtures ---- */

/* An indexed triangle mesh being built. */
typedef struct fx_mesh {
    int nv, ni, cap_v, cap_i;
    float *p, *n, *uv0, *uv1; /* uv1 NULL: no TEXCOORD_1 */
    uint32_t *idx;
} fx_mesh;

static bool fx_reserve(fx_mesh *m, int nv, int ni, bool uv1)
{
    m->cap_v = m->nv + nv, m->cap_i = m->ni + ni;
    m->p = realloc(m->p, sizeof(float) * 3 * (size_t)m->cap_v);
    m->n = realloc(m->n, sizeof(float) * 3 * (size_t)m->cap_v);
    m->uv0 = realloc(m->uv0, sizeof(float) * 2 * (size_t)m->cap_v);
    if (uv1) m->uv1 = realloc(m->uv1, sizeof(float) * 2 * (size_t)m->cap_v);
    m->idx = realloc(m->idx, sizeof(uint32_t) * (size_t)m->cap_i);
    return m->p && m->n && m->uv0 && (!uv1 || m->uv1) && m->idx;
}

static void fx_free(fx_mesh *m)
{
    free(m->p), free(m->n), free(m->uv0), free(m->uv1), free(m->idx);
    memset(m, 0, sizeof *m);
}

static int fx_vertex(fx_mesh *m, const double p[3], const double n[3], double u, double v)
{
    int k = m->nv++;
    for (int c = 0; c < 3; c++) m->p[k * 3 + c] = (float)p[c], m->n[k * 3 + c] = (float)n[c];
    m->uv0[k * 2] = (float)u, m->uv0[k * 2 + 1] = (float)v;
    return k;
}

static void fx_tri(fx_mesh *m, int a, int b, int c)
{
    m->idx[m->ni++] = (uint32_t)a, m->idx[m->ni++] = (uint32_t)b, m->idx[m->ni++] = (uint32_t)c;
}

/* The triangles of a (cols+1) x (rows+1) vertex grid from `base`: (a, b, c), (b, d, c) per quad,
 * or the other winding with `flip`; with `poles`, the rows that collapse to a point at either end
 * keep only their triangle with area. */
static void fx_grid(fx_mesh *m, int base, int cols, int rows, bool flip, bool poles)
{
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < cols; i++) {
            int a = base + j * (cols + 1) + i, b = a + 1, c = a + cols + 1, d = c + 1;
            if (!(poles && j == 0)) flip ? fx_tri(m, a, c, b) : fx_tri(m, a, b, c);
            if (!(poles && j == rows - 1)) flip ? fx_tri(m, b, c, d) : fx_tri(m, b, d, c);
        }
}

enum { SPH_U = 48, SPH_V = 24 };

/* A lat-long sphere as nacre's built-in one lays it out (u = 0.5 faces +Z, v = 0 at +Y, the seam
 * at -Z, the pole rows collapsed). `mirror`: UV0's u folds at the seam and at the front, so the
 * halves x > 0 and x < 0 cover the same texels mirrored, and the vertices of the fold line are
 * shared by both halves. `uv1`: TEXCOORD_1 is the unique lat-long (u = i / SPH_U). `turn`: the
 * sphere is turned by that many radians about +Y (its UV0 stays). */
static bool fx_sphere(fx_mesh *m, const double centre[3], double radius, double turn, bool mirror, bool uv1)
{
    const int cols = SPH_U, rows = SPH_V;
    if (!fx_reserve(m, (cols + 1) * (rows + 1), 3 * 2 * cols * (rows - 1), uv1)) return false;
    const int base = m->nv;
    for (int j = 0; j <= rows; j++)
        for (int i = 0; i <= cols; i++) {
            double u = (double)i / cols, v = (double)j / rows, th = PI * v, ph = 2 * PI * u;
            double d[3] = {-sin(th) * sin(ph + turn), cos(th), -sin(th) * cos(ph + turn)}, p[3];
            for (int c = 0; c < 3; c++) p[c] = centre[c] + radius * d[c];
            double u0 = mirror ? (u <= 0.5 ? 2 * u : 2 * (1 - u)) : u;
            int k = fx_vertex(m, p, d, u0, v);
            if (uv1) m->uv1[k * 2] = (float)u, m->uv1[k * 2 + 1] = (float)v;
        }
    fx_grid(m, base, cols, rows, true, true);
    return true;
}

/* A torus around +Y (ring radius R, tube radius r) whose UV0 is (u_span * i / cols, v0 + v_span
 * * j / rows): tiled, the way a repeating texture is laid on. */
static bool fx_torus(fx_mesh *m, double R, double r, double u_span, double v0, double v_span)
{
    const int cols = 48, rows = 24;
    if (!fx_reserve(m, (cols + 1) * (rows + 1), 6 * cols * rows, false)) return false;
    const int base = m->nv;
    for (int j = 0; j <= rows; j++)
        for (int i = 0; i <= cols; i++) {
            double ph = 2 * PI * i / cols, ps = 2 * PI * j / rows;
            double n[3] = {cos(ps) * cos(ph), sin(ps), -cos(ps) * sin(ph)};
            double rho = R + r * cos(ps);
            double p[3] = {rho * cos(ph), r * sin(ps), -rho * sin(ph)};
            fx_vertex(m, p, n, u_span * i / cols, v0 + v_span * j / rows);
        }
    fx_grid(m, base, cols, rows, false, false); /* dP/dphi x dP/dpsi points outwards: (a, b, c) is CCW */
    return true;
}

/* A ribbon that climbs two turns of a helix around +Y, its UV0 the annulus 0.5 + rho (cos, sin)
 * traced twice: one orientation throughout, so cutting islands cannot separate the turns. */
static bool fx_helix(fx_mesh *m)
{
    const int cols = 96, rows = 4;
    const double r0 = 0.04, r1 = 0.08, rise = 0.05; /* metres per turn */
    if (!fx_reserve(m, (cols + 1) * (rows + 1), 6 * cols * rows, false)) return false;
    const int base = m->nv;
    const double n[3] = {0, 1, 0}; /* nearly flat: the loader keeps the given normals */
    for (int j = 0; j <= rows; j++)
        for (int i = 0; i <= cols; i++) {
            double th = 4 * PI * i / cols, rho = r0 + (r1 - r0) * j / rows;
            double p[3] = {rho * cos(th), rise * th / (2 * PI), -rho * sin(th)};
            double s = 0.45 * rho / r1;
            fx_vertex(m, p, n, 0.5 + s * cos(th), 0.5 - s * sin(th));
        }
    fx_grid(m, base, cols, rows, true, false);
    return true;
}

static void put_u32(uint8_t *p, uint32_t v) { memcpy(p, &v, 4); }

/* One mesh, one node, everything in one embedded base64 buffer (uint32 indices). */
static int fx_write(const char *path, const char *name, const fx_mesh *m)
{
    const size_t nv = (size_t)m->nv, ni = (size_t)m->ni;
    const size_t pos_off = 0, nrm_off = nv * 12, uv0_off = 2 * nv * 12, uv1_off = uv0_off + nv * 8;
    const size_t idx_off = uv1_off + (m->uv1 ? nv * 8 : 0), total = idx_off + ni * 4;
    uint8_t *buf = calloc(1, total);
    if (!buf) return 1;
    float mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t k = 0; k < nv; k++) {
        for (int c = 0; c < 3; c++) {
            put_f32(buf + pos_off + k * 12 + (size_t)c * 4, m->p[k * 3 + (size_t)c]);
            put_f32(buf + nrm_off + k * 12 + (size_t)c * 4, m->n[k * 3 + (size_t)c]);
            mn[c] = fminf(mn[c], m->p[k * 3 + (size_t)c]);
            mx[c] = fmaxf(mx[c], m->p[k * 3 + (size_t)c]);
        }
        for (int c = 0; c < 2; c++) {
            put_f32(buf + uv0_off + k * 8 + (size_t)c * 4, m->uv0[k * 2 + (size_t)c]);
            if (m->uv1) put_f32(buf + uv1_off + k * 8 + (size_t)c * 4, m->uv1[k * 2 + (size_t)c]);
        }
    }
    for (size_t i = 0; i < ni; i++) put_u32(buf + idx_off + i * 4, m->idx[i]);

    FILE *f = fopen(path, "wb");
    if (!f) {
        perror(path);
        free(buf);
        return 1;
    }
    const int uv1 = m->uv1 != NULL;
    fprintf(f,
            "{\n"
            "  \"asset\": {\"version\": \"2.0\", \"generator\": \"nacre tools/gen_fixture.c\"},\n"
            "  \"scene\": 0,\n"
            "  \"scenes\": [{\"nodes\": [0]}],\n"
            "  \"nodes\": [{\"name\": \"%s\", \"mesh\": 0}],\n"
            "  \"meshes\": [{\"name\": \"%s\", \"primitives\": [{\"attributes\": "
            "{\"POSITION\": 0, \"NORMAL\": 1, \"TEXCOORD_0\": 2%s}, \"indices\": %d, \"mode\": 4}]}],\n"
            "  \"accessors\": [\n"
            "    {\"bufferView\": 0, \"componentType\": 5126, \"count\": %zu, \"type\": \"VEC3\",\n"
            "     \"min\": [%.9g, %.9g, %.9g], \"max\": [%.9g, %.9g, %.9g]},\n"
            "    {\"bufferView\": 1, \"componentType\": 5126, \"count\": %zu, \"type\": \"VEC3\"},\n"
            "    {\"bufferView\": 2, \"componentType\": 5126, \"count\": %zu, \"type\": \"VEC2\"},\n",
            name, name, uv1 ? ", \"TEXCOORD_1\": 3" : "", uv1 ? 4 : 3, nv, mn[0], mn[1], mn[2], mx[0],
            mx[1], mx[2], nv, nv);
    if (uv1) fprintf(f, "    {\"bufferView\": 3, \"componentType\": 5126, \"count\": %zu, \"type\": \"VEC2\"},\n", nv);
    fprintf(f,
            "    {\"bufferView\": %d, \"componentType\": 5125, \"count\": %zu, \"type\": \"SCALAR\"}\n"
            "  ],\n"
            "  \"bufferViews\": [\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n",
            uv1 ? 4 : 3, ni, pos_off, nv * 12, nrm_off, nv * 12, uv0_off, nv * 8);
    if (uv1)
        fprintf(f, "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n",
                uv1_off, nv * 8);
    fprintf(f,
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34963}\n"
            "  ],\n"
            "  \"buffers\": [{\"byteLength\": %zu, \"uri\": \"data:application/octet-stream;base64,",
            idx_off, ni * 4, total);
    base64(f, buf, total);
    fprintf(f, "\"}]\n}\n");
    free(buf);
    if (fclose(f) != 0) {
        perror(path);
        return 1;
    }
    return 0;
}

static int write_lightmap_fixtures(const char *dir)
{
    static const char *const names[] = {"mirrored", "stacked", "tiled", "uv1", "folded"};
    int rc = 0;
    for (size_t i = 0; i < sizeof names / sizeof names[0] && rc == 0; i++) {
        fx_mesh m = {0};
        const double origin[3] = {0, 0, 0}, left[3] = {-0.045, 0, 0}, right[3] = {0.07, 0.01, 0.01};
        bool ok;
        switch (i) {
        case 0: ok = fx_sphere(&m, origin, 0.1, 0, true, false); break;
        case 1: ok = fx_sphere(&m, left, 0.06, 0, false, false) && fx_sphere(&m, right, 0.035, PI, false, false); break;
        case 2: ok = fx_torus(&m, 0.07, 0.03, 4.0, -1.0, 2.0); break;
        case 3: ok = fx_sphere(&m, origin, 0.1, 0, true, true); break;
        default: ok = fx_helix(&m); break;
        }
        char path[4096];
        snprintf(path, sizeof path, "%s/lm_%s.gltf", dir, names[i]);
        rc = ok ? fx_write(path, names[i], &m) : 1;
        if (!ok) fprintf(stderr, "%s: out of memory\n", path);
        fx_free(&m);
    }
    return rc;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--lightmap-uv") == 0) return write_lightmap_fixtures(argv[2]);
    if (argc != 2) {
        fprintf(stderr, "usage: %s OUT.gltf | --lightmap-uv DIR\n", argv[0]);
        return 2;
    }
    const size_t pos_off = 0, nrm_off = NV * 12, uv_off = 2 * NV * 12, idx_off = uv_off + NV * 8;
    const size_t total = idx_off + NI * 2;
    uint8_t *buf = calloc(1, total);
    if (!buf) return 1;
    float mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int j = 0; j <= SEG_V; j++)
        for (int i = 0; i <= SEG_U; i++) {
            int k = j * (SEG_U + 1) + i;
            double u = (double)i / SEG_U, v = (double)j / SEG_V;
            double ph = 2 * PI * u, ps = 2 * PI * v;
            double n[3] = {cos(ps) * cos(ph), cos(ps) * sin(ph), sin(ps)};
            double rho = RING + TUBE * cos(ps);
            float p[3] = {(float)(rho * cos(ph)), (float)(rho * sin(ph)), (float)(TUBE * sin(ps))};
            for (int c = 0; c < 3; c++) {
                put_f32(buf + pos_off + (size_t)k * 12 + (size_t)c * 4, p[c]);
                put_f32(buf + nrm_off + (size_t)k * 12 + (size_t)c * 4, (float)n[c]);
                mn[c] = fminf(mn[c], p[c]);
                mx[c] = fmaxf(mx[c], p[c]);
            }
            put_f32(buf + uv_off + (size_t)k * 8, (float)u);
            put_f32(buf + uv_off + (size_t)k * 8 + 4, (float)v);
        }
    /* cross(dP/du, dP/dv) points outwards, so (00, 10, 01) winds CCW seen from outside. */
    size_t q = 0;
    for (int j = 0; j < SEG_V; j++)
        for (int i = 0; i < SEG_U; i++) {
            uint16_t a = (uint16_t)(j * (SEG_U + 1) + i), b = (uint16_t)(a + 1);
            uint16_t c = (uint16_t)(a + SEG_U + 1), d = (uint16_t)(c + 1);
            uint16_t tri[6] = {a, b, c, b, d, c};
            for (int t = 0; t < 6; t++, q++) memcpy(buf + idx_off + q * 2, &tri[t], 2);
        }

    FILE *f = fopen(argv[1], "wb");
    if (!f) {
        perror(argv[1]);
        free(buf);
        return 1;
    }
    fprintf(f,
            "{\n"
            "  \"asset\": {\"version\": \"2.0\", \"generator\": \"nacre tools/gen_fixture.c\"},\n"
            "  \"scene\": 0,\n"
            "  \"scenes\": [{\"nodes\": [0]}],\n"
            "  \"nodes\": [\n"
            "    {\"name\": \"lift\", \"translation\": [0, 0.02, 0], \"children\": [1]},\n"
            "    {\"name\": \"torus\", \"mesh\": 0, \"scale\": [0.5, 0.5, 0.5],\n"
            "     \"rotation\": [-0.70710678118654752, 0, 0, 0.70710678118654752]}\n"
            "  ],\n"
            "  \"meshes\": [{\"name\": \"torus\", \"primitives\": [{\"attributes\": "
            "{\"POSITION\": 0, \"NORMAL\": 1, \"TEXCOORD_0\": 2}, \"indices\": 3, \"mode\": 4}]}],\n"
            "  \"accessors\": [\n"
            "    {\"bufferView\": 0, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC3\",\n"
            "     \"min\": [%.9g, %.9g, %.9g], \"max\": [%.9g, %.9g, %.9g]},\n"
            "    {\"bufferView\": 1, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC3\"},\n"
            "    {\"bufferView\": 2, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC2\"},\n"
            "    {\"bufferView\": 3, \"componentType\": 5123, \"count\": %d, \"type\": \"SCALAR\"}\n"
            "  ],\n"
            "  \"bufferViews\": [\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34963}\n"
            "  ],\n"
            "  \"buffers\": [{\"byteLength\": %zu, \"uri\": \"data:application/octet-stream;base64,",
            NV, mn[0], mn[1], mn[2], mx[0], mx[1], mx[2], NV, NV, NI, pos_off, (size_t)NV * 12,
            nrm_off, (size_t)NV * 12, uv_off, (size_t)NV * 8, idx_off, (size_t)NI * 2, total);
    base64(f, buf, total);
    fprintf(f, "\"}]\n}\n");
    free(buf);
    if (fclose(f) != 0) {
        perror(argv[1]);
        return 1;
    }
    return 0;
}
