/* The UV analysis behind every mesh's light-map UV (engine/mesh/mesh_uv.c, uv_atlas.c), on the CPU:
 * texel coverage by the fill rule, islands (welded by value, cut at mirror lines and creases),
 * the choice of TEXCOORD_1 / UV0 / atlas on the built-in meshes, the lm_*.gltf fixtures and the
 * shared assets (when present), the atlas's placement and texel density, the refusal of a mesh
 * without unique light maps, and the CPU reference's refusal of light-map UVs other than UV0. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mesh_uv.h"
#include "uv_chart.h"
#include "nacre/nacre.h"
#ifdef NACRE_TEST_REF
#include "nacre/ref.h"
#endif
#include "testlib.h"

/* ---- hand-made meshes ---- */

typedef struct quad {
    float p[4][3];  /* corners, counter-clockwise seen from the front */
    float uv[4][2];
} quad;

/* A mesh of quads (two triangles each, corners shared by index within a quad only), with a
 * constant UV density: enough for the analysis, which reads positions, UVs and densities. */
static nacre_mesh *quads_mesh(const quad *q, int n)
{
    nacre_mesh *m = calloc(1, sizeof *m);
    m->name = malloc(8);
    strcpy(m->name, "quads");
    m->vertex_count = 4 * (uint32_t)n, m->index_count = 6 * (uint32_t)n;
    m->vertices = calloc(m->vertex_count, sizeof *m->vertices);
    m->indices = calloc(m->index_count, sizeof *m->indices);
    for (int i = 0; i < n; ++i) {
        for (int c = 0; c < 4; ++c) {
            nacre_vertex *v = &m->vertices[4 * i + c];
            memcpy(v->position, q[i].p[c], sizeof v->position);
            memcpy(v->uv, q[i].uv[c], sizeof v->uv);
            v->uv_density[0] = v->uv_density[1] = 0.1f;
        }
        static const uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
        for (int k = 0; k < 6; ++k) m->indices[6 * i + k] = 4 * (uint32_t)i + tri[k];
    }
    return m;
}

/* An axis-aligned unit quad in the z = z0 plane with its UVs. */
static quad flat_quad(float x0, float y0, float z0, float u0, float v0, float u1, float v1)
{
    return (quad){{{x0, y0, z0}, {x0 + 1, y0, z0}, {x0 + 1, y0 + 1, z0}, {x0, y0 + 1, z0}},
                  {{u0, v1}, {u1, v1}, {u1, v0}, {u0, v0}}};
}

static nacre_uv_report islands_of(const nacre_mesh *m, uint32_t *count)
{
    nacre_uv_report r = {0};
    uint32_t *island = malloc(sizeof *island * (m->index_count / 3));
    bool *deg = NULL;
    CHECK(nacre_uv_islands(m, (nacre_uv_set){m->vertices[0].uv, sizeof(nacre_vertex) / sizeof(float)}, island, count,
                           &deg, &r));
    free(island), free(deg);
    return r;
}

/* ---- coverage ---- */

static double overlap_of(const float *uv, const uint32_t *idx, uint32_t n)
{
    double o = -1;
    CHECK(nacre_uv_overlap((nacre_uv_set){uv, 2}, idx, n, NACRE_UV_GRID, &o));
    return o;
}

static void test_overlap(void)
{
    /* Two triangles tiling the square: the diagonal runs through 256 texel centres, which the
     * fill rule gives to one of them. A second pair over the left half shares exactly half. */
    const float uv[] = {0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 0.5f, 0, 0.5f, 1, 0, 1};
    const uint32_t idx[] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    CHECK_NEAR(overlap_of(uv, idx, 6), 0.0, 0.0);
    CHECK_NEAR(overlap_of(uv, idx, 12), 0.5, 0.0);
    /* Either winding counts the same (mirrored UVs). */
    const uint32_t flipped[] = {0, 2, 1, 0, 3, 2, 4, 6, 5, 4, 7, 6};
    CHECK_NEAR(overlap_of(uv, flipped, 12), 0.5, 0.0);
    /* A fan of 8 triangles around an apex on a texel centre: the apex is counted once. */
    float fan[2 * 9];
    uint32_t fi[3 * 8];
    fan[0] = fan[1] = 128.5f / 256;
    for (int k = 0; k < 8; ++k) {
        fan[2 + 2 * k] = fan[0] + 0.3f * (float)cos(k * 0.785398163), fan[3 + 2 * k] = fan[1] + 0.3f * (float)sin(k * 0.785398163);
        fi[3 * k] = 0, fi[3 * k + 1] = 1 + (uint32_t)k, fi[3 * k + 2] = 1 + (uint32_t)(k + 1) % 8;
    }
    CHECK_NEAR(overlap_of(fan, fi, 24), 0.0, 0.0);
    /* Outside [0,1]^2 counts nothing: a triangle of area 1/2 with 1/8 of it past u = 1, and a
     * triangle of area 1/8 inside it: 1/8 of 3/8 shared. */
    const float out[] = {0.5f, 0, 1.5f, 0, 0.5f, 1, 0.5f, 0, 1, 0, 0.5f, 0.5f};
    const uint32_t oi[] = {0, 1, 2, 3, 4, 5};
    CHECK_NEAR(overlap_of(out, oi, 6), 1.0 / 3.0, 0.01);
}

/* ---- islands ---- */

static void test_islands(void)
{
    uint32_t n;
    /* Two quads side by side sharing an edge (by value: separate vertices, one of them at v = -0
     * where the other has +0), UVs continuous: one island. */
    quad strip[2] = {flat_quad(0, 0, 0, 0, 0, 0.5f, 0.5f), flat_quad(1, 0, 0, 0.5f, 0, 1, 0.5f)};
    strip[1].uv[3][1] = -0.0f;
    nacre_mesh *m = quads_mesh(strip, 2);
    nacre_uv_report r = islands_of(m, &n);
    CHECK_MSG(n == 1 && r.islands == 1, "strip: %u islands", n);
    CHECK(r.degenerate_islands == 0 && r.outside_islands == 0);
    nacre_mesh_destroy(m);

    /* The same, the second quad's UVs mirrored about the shared edge: two islands. */
    quad mirror[2] = {flat_quad(0, 0, 0, 0, 0, 0.5f, 0.5f), flat_quad(1, 0, 0, 0, 0, 0.5f, 0.5f)};
    for (int c = 0; c < 4; ++c) mirror[1].uv[c][0] = 1.0f - mirror[1].uv[c][0] - 0.5f;
    m = quads_mesh(mirror, 2);
    r = islands_of(m, &n);
    CHECK_MSG(n == 2, "mirrored: %u islands", n);
    nacre_mesh_destroy(m);

    /* A crease of 90 degrees cuts, one of 30 does not. */
    quad fold[2] = {flat_quad(0, 0, 0, 0, 0, 0.5f, 0.5f), flat_quad(1, 0, 0, 0.5f, 0, 1, 0.5f)};
    for (int c = 0; c < 4; ++c) {
        float x = fold[1].p[c][0] - 1; /* turn the second quad about the shared edge x = 1 */
        fold[1].p[c][0] = 1 + x * 0.8660254f, fold[1].p[c][2] = -x * 0.5f;
    }
    m = quads_mesh(fold, 2);
    islands_of(m, &n);
    CHECK_MSG(n == 1, "30-degree fold: %u islands", n);
    nacre_mesh_destroy(m);
    for (int c = 0; c < 4; ++c) {
        float z = fold[1].p[c][2] / -0.5f; /* x - 1 */
        fold[1].p[c][0] = 1, fold[1].p[c][2] = -z;
    }
    m = quads_mesh(fold, 2);
    islands_of(m, &n);
    CHECK_MSG(n == 2, "90-degree fold: %u islands", n);
    nacre_mesh_destroy(m);

    /* A quad without UV area, and one reaching past u = 1. */
    quad odd[2] = {flat_quad(0, 0, 0, 0.3f, 0.3f, 0.3f, 0.3f), flat_quad(3, 0, 0, 0.5f, 0, 1.5f, 0.5f)};
    m = quads_mesh(odd, 2);
    r = islands_of(m, &n);
    CHECK_MSG(n == 2 && r.degenerate_islands == 1 && r.outside_islands == 1, "%u islands, %u degenerate, %u outside",
              n, r.degenerate_islands, r.outside_islands);
    nacre_mesh_destroy(m);
}

/* ---- the atlas on a hand-made mesh ---- */

/* Every triangle's light-map edges are its UV0 edges through its vertices' 2x2 (parallax), where
 * UV0 has area (the 2x2 is zero elsewhere). */
static double worst_map_error(const nacre_mesh *m)
{
    double worst = 0;
    for (uint32_t t = 0; t < m->index_count / 3; ++t) {
        const nacre_vertex *v0 = &m->vertices[m->indices[3 * t]];
        for (int c = 1; c < 3; ++c) {
            const nacre_vertex *v = &m->vertices[m->indices[3 * t + c]];
            double du = (double)v->uv[0] - v0->uv[0], dv = (double)v->uv[1] - v0->uv[1];
            const float *M = v0->lm_from_uv;
            if (M[0] == 0 && M[1] == 0 && M[2] == 0 && M[3] == 0) continue;
            double eu = v->lm_uv[0] - v0->lm_uv[0] - (M[0] * du + M[2] * dv);
            double ev = v->lm_uv[1] - v0->lm_uv[1] - (M[1] * du + M[3] * dv);
            worst = fmax(worst, fmax(fabs(eu), fabs(ev)));
        }
    }
    return worst;
}

static bool lm_inside(const nacre_mesh *m)
{
    for (uint32_t i = 0; i < m->index_count; ++i) {
        const float *q = m->vertices[m->indices[i]].lm_uv;
        if (!(q[0] >= 0 && q[0] <= 1 && q[1] >= 0 && q[1] <= 1)) return false;
    }
    return true;
}

static void test_hand_atlas(void)
{
    /* Two stacked quads (same UVs) and a third without UV area: three islands, the third laid
     * flat in its own plane; every vertex is used by one island only, so none is split. */
    quad q[3] = {flat_quad(0, 0, 0, 0, 0, 1, 1), flat_quad(0, 0, 1, 0, 0, 1, 1), flat_quad(0, 3, 0, 0.5f, 0.5f, 0.5f, 0.5f)};
    nacre_mesh *m = quads_mesh(q, 3);
    nacre_error err = {0};
    CHECK_MSG(nacre_mesh_lightmap_setup(m, NULL, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(m->lightmap_uv == NACRE_LIGHTMAP_UV_ATLAS, "lightmap_uv %s", nacre_lightmap_uv_name(m->lightmap_uv));
    CHECK(m->uv0_report.islands == 3 && m->uv0_report.degenerate_islands == 1);
    CHECK_NEAR(m->uv0_report.overlap, 1.0, 1e-6);
    CHECK_NEAR(m->lightmap_overlap, 0.0, 0.0);
    CHECK((m->vertex_count - nacre_mesh_skirt_vertex_count(m)) == 12);
    CHECK(lm_inside(m));
    /* The three islands have the same world area, so the same texels: equal light-map areas. */
    double area[3];
    for (int i = 0; i < 3; ++i) {
        const float *a = m->vertices[4 * i].lm_uv, *b = m->vertices[4 * i + 1].lm_uv, *c = m->vertices[4 * i + 2].lm_uv;
        area[i] = fabs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
    }
    CHECK_MSG(fabs(area[0] / area[1] - 1) < 1e-4 && fabs(area[2] / area[0] - 1) < 1e-4, "areas %g %g %g", area[0], area[1],
              area[2]);
    /* Parallax: a scale on the two with UV area (light-map units per UV unit, density to match),
     * nothing where UV0 has no area. */
    const nacre_vertex *v = &m->vertices[0], *flat = &m->vertices[8];
    CHECK(v->lm_from_uv[0] > 0 && v->lm_from_uv[0] == v->lm_from_uv[3] && v->lm_from_uv[1] == 0 && v->lm_from_uv[2] == 0);
    /* density x scale is metres per UV0 unit, from the geometry: the quad is 1 m per UV unit */
    CHECK_NEAR(v->lm_density[0] * v->lm_from_uv[0], 1.0, 1e-5);
    CHECK(flat->lm_from_uv[0] == 0 && flat->lm_from_uv[3] == 0);
    CHECK_NEAR(worst_map_error(m), 0.0, 1e-5);
    nacre_mesh_destroy(m);

    /* A TEXCOORD_1 that overlaps is measured and passed over for UV0, unique here. */
    quad two[2] = {flat_quad(0, 0, 0, 0, 0, 0.5f, 0.5f), flat_quad(0, 0, 1, 0.5f, 0.5f, 1, 1)};
    m = quads_mesh(two, 2);
    float uv1[16];
    for (int i = 0; i < 8; ++i) uv1[2 * i] = m->vertices[i % 4].uv[0], uv1[2 * i + 1] = m->vertices[i % 4].uv[1];
    CHECK_MSG(nacre_mesh_lightmap_setup(m, uv1, &err) == NACRE_OK, "%s", err.message);
    CHECK(m->uv1_report.present && m->uv1_report.overlap == 1 && m->uv0_report.overlap == 0);
    CHECK_MSG(m->lightmap_uv == NACRE_LIGHTMAP_UV_UV0, "UV1 overlapping, UV0 unique: %s", nacre_lightmap_uv_name(m->lightmap_uv));
    nacre_mesh_destroy(m);
}

/* ---- real meshes ---- */

static nacre_mesh *load(const char *name)
{
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_is_builtin(name) ? nacre_mesh_create_builtin(name, &m, &err) : nacre_mesh_load(name, &m, &err);
    CHECK_MSG(r == NACRE_OK, "%s: %s", name, err.message);
    return m;
}

static const char *fixture(const char *name)
{
    static char rel[64];
    snprintf(rel, sizeof rel, "tests/data/lm_%s.gltf", name);
    return nt_src(rel);
}

/* UV0 as it is: the light-map fields are UV0's, bit for bit (the goldens depend on it). */
static void test_builtins(void)
{
    static const char *const names[] = {"sphere", "plane", "cube", "heart"};
    static const uint32_t islands[] = {1, 1, 6, 1};
    for (int i = 0; i < 4; ++i) {
        nacre_mesh *m = load(names[i]);
        if (!m) continue;
        CHECK_MSG(m->lightmap_uv == NACRE_LIGHTMAP_UV_UV0, "%s: %s", names[i], nacre_lightmap_uv_name(m->lightmap_uv));
        CHECK_MSG(m->uv0_report.islands == islands[i], "%s: %u islands", names[i], m->uv0_report.islands);
        CHECK(m->uv0_report.overlap == 0 && m->uv0_report.outside_islands == 0 && !m->uv1_report.present);
        bool same = true;
        for (uint32_t k = 0; k < m->vertex_count; ++k) {
            const nacre_vertex *v = &m->vertices[k];
            same = same && !memcmp(v->lm_uv, v->uv, sizeof v->uv) && !memcmp(v->lm_density, v->uv_density, sizeof v->uv_density) &&
                   v->lm_from_uv[0] == 1 && v->lm_from_uv[1] == 0 && v->lm_from_uv[2] == 0 && v->lm_from_uv[3] == 1;
        }
        CHECK_MSG(same, "%s: light-map fields differ from UV0's", names[i]);
        nacre_mesh_destroy(m);
    }
    nacre_mesh *m = load(nt_src("tests/data/fixture.gltf"));
    if (m) CHECK(m->lightmap_uv == NACRE_LIGHTMAP_UV_UV0);
    nacre_mesh_destroy(m);
}

/* Mean light-map density of the vertices with x below / above `split` (the stacked spheres). */
static void mean_density(const nacre_mesh *m, float split, double out[2])
{
    double s[2] = {0, 0};
    int n[2] = {0, 0};
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        int k = m->vertices[i].position[0] > split;
        s[k] += m->vertices[i].lm_density[0] / m->vertices[i].uv_density[0], n[k]++;
    }
    out[0] = n[0] ? s[0] / n[0] : 0, out[1] = n[1] ? s[1] / n[1] : 0;
}

static void test_fixtures(void)
{
    nacre_mesh *m = load(fixture("mirrored"));
    if (m) {
        CHECK(m->lightmap_uv == NACRE_LIGHTMAP_UV_ATLAS && m->uv0_report.islands == 2);
        CHECK_MSG(m->uv0_report.overlap > 0.9, "mirrored: UV0 overlap %g", m->uv0_report.overlap);
        CHECK(m->lightmap_overlap == 0 && lm_inside(m));
        CHECK_MSG((m->vertex_count - nacre_mesh_skirt_vertex_count(m)) == 1225 + 23, "mirrored: %u vertices (the 23 on the fold line between the poles split)",
                  (m->vertex_count - nacre_mesh_skirt_vertex_count(m)));
        CHECK_NEAR(worst_map_error(m), 0.0, 1e-5);
        nacre_mesh_destroy(m);
    }
    m = load(fixture("stacked"));
    if (m) {
        CHECK(m->lightmap_uv == NACRE_LIGHTMAP_UV_ATLAS && m->uv0_report.islands == 2);
        CHECK_NEAR(m->uv0_report.overlap, 1.0, 1e-3);
        CHECK(m->lightmap_overlap == 0 && lm_inside(m));
        /* Texel density follows world area: both spheres get the same metres per texel, so the
         * ratio light-map density / UV0 density is the inverse of each island's scale. */
        double d[2];
        mean_density(m, 0.025f, d);
        CHECK_MSG(fabs(d[1] / d[0] * 0.035 / 0.06 - 1) < 1e-3, "island scales %g, %g", 1 / d[0], 1 / d[1]);
        nacre_mesh_destroy(m);
    }
    m = load(fixture("tiled"));
    if (m) {
        CHECK(m->lightmap_uv == NACRE_LIGHTMAP_UV_ATLAS);
        CHECK(m->uv0_report.islands == 1 && m->uv0_report.outside_islands == 1);
        CHECK(m->lightmap_overlap == 0 && lm_inside(m));
        nacre_mesh_destroy(m);
    }
    m = load(fixture("uv1"));
    if (m) {
        CHECK(m->lightmap_uv == NACRE_LIGHTMAP_UV_UV1 && m->uv1_report.present && m->uv1_report.islands == 1);
        CHECK(m->uv0_report.overlap > 0.9 && m->uv1_report.overlap == 0);
        /* no atlas, no split: the file's 1225, and 23 copies where UV0's mirrored halves meet (one
         * per tangent handedness, engine/mesh/mesh.c split_handedness) */
        CHECK_MSG((m->vertex_count - nacre_mesh_skirt_vertex_count(m)) == 1248, "%u", (m->vertex_count - nacre_mesh_skirt_vertex_count(m)));
        /* TEXCOORD_1 is the lat-long; UV0 runs the same way on the half x < 0 and mirrored on
         * x > 0, so the UV0-to-light-map map keeps or flips orientation accordingly. */
        int kept = 0, flipped = 0, wrong = 0;
        for (uint32_t i = 0; i < m->vertex_count; ++i) {
            const nacre_vertex *v = &m->vertices[i];
            float det = v->lm_from_uv[0] * v->lm_from_uv[3] - v->lm_from_uv[1] * v->lm_from_uv[2];
            if (fabsf(v->position[0]) < 0.05f || fabsf(v->position[1]) > 0.05f) continue;
            if (v->position[0] < 0) det > 0 ? kept++ : wrong++;
            else det < 0 ? flipped++ : wrong++;
        }
        CHECK_MSG(kept > 0 && flipped > 0 && wrong == 0, "uv1: %d kept, %d flipped, %d wrong", kept, flipped, wrong);
        nacre_mesh_destroy(m);
    }
    /* the failure classes of real assets: each gets a unique light-map UV of the kind it needs */
    m = load(fixture("slivers"));
    if (m) {
        CHECK_MSG(m->uv0_report.islands == m->index_count / 3, "slivers: %u islands", m->uv0_report.islands);
        CHECK(m->lightmap_uv == NACRE_LIGHTMAP_UV_CHARTS && m->lightmap_overlap == 0 && lm_inside(m));
        nacre_mesh_destroy(m);
    }
    m = load(fixture("zero_area"));
    if (m) {
        CHECK(m->uv0_report.degenerate_islands == 1);
        CHECK(m->lightmap_uv != NACRE_LIGHTMAP_UV_UV0 && m->lightmap_uv != NACRE_LIGHTMAP_UV_NONE && m->lightmap_overlap == 0);
        nacre_mesh_destroy(m);
    }
    m = load(fixture("uv1_some"));
    if (m) {
        CHECK(m->uv1_report.present && m->uv1_report.triangles * 2 == m->index_count / 3);
        CHECK(m->lightmap_uv == NACRE_LIGHTMAP_UV_CHARTS && m->lightmap_overlap == 0 && lm_inside(m));
        char text[1024];
        nacre_mesh_summary(m, text, sizeof text);
        CHECK_STR_CONTAINS(text, "TEXCOORD_1 where it is unique");
        nacre_mesh_destroy(m);
    }
    m = load(fixture("folded"));
    if (m) {
        /* its UV0 island overlaps itself (the duck's failure): charts of the geometry instead */
        CHECK_MSG(m->lightmap_uv == NACRE_LIGHTMAP_UV_CHARTS, "folded: %s", nacre_lightmap_uv_name(m->lightmap_uv));
        CHECK(m->lightmap_overlap == 0 && lm_inside(m));
        char text[1024];
        nacre_mesh_summary(m, text, sizeof text);
        CHECK_STR_CONTAINS(text, "lightmap_uv: charts");
        nacre_mesh_destroy(m);
    }
}

/* Charts of the geometry: a cube of 6 x 16 quads all with one UV0 square (everything stacked)
 * gets one chart per face (the 50-degree cone), none overlapping, every triangle inside, the
 * skirts along every chart border and a texel floor for all. */
static void test_charts(void)
{
    enum { N = 4 };
    quad q[6 * N * N];
    int k = 0;
    for (int f = 0; f < 6; ++f)
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) {
                /* face f: axis a = f / 2 fixed at 0 or N; the quad (i, j) in the other two */
                int a = f / 2, b = (a + 1) % 3, c = (a + 2) % 3;
                float at = f % 2 ? (float)N : 0.0f, corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
                for (int v = 0; v < 4; ++v) {
                    int w = f % 2 ? v : 3 - v; /* counter-clockwise seen from outside */
                    q[k].p[v][a] = at, q[k].p[v][b] = (float)i + corner[w][0], q[k].p[v][c] = (float)j + corner[w][1];
                    q[k].uv[v][0] = corner[w][0], q[k].uv[v][1] = corner[w][1];
                }
                k++;
            }
    nacre_mesh *m = quads_mesh(q, k);
    nacre_error err = {0};
    CHECK_MSG(nacre_mesh_lightmap_setup(m, NULL, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(m->lightmap_uv == NACRE_LIGHTMAP_UV_CHARTS, "lightmap_uv %s", nacre_lightmap_uv_name(m->lightmap_uv));
    CHECK_NEAR(m->lightmap_overlap, 0.0, 0.0);
    CHECK(lm_inside(m));
    /* a face's border: 4 N edges, each a skirt of 6 indices */
    CHECK_MSG(m->lm_index_count == m->index_count + 6 * 6 * 4 * N, "skirt indices %u", m->lm_index_count - m->index_count);
    /* every skirt vertex extrapolates its face's plane: it stays in the face's plane */
    for (uint32_t i = (m->vertex_count - nacre_mesh_skirt_vertex_count(m)); i < m->vertex_count; ++i) {
        const float *p = m->vertices[i].position;
        int on = 0;
        for (int a = 0; a < 3; ++a) on += fabsf(p[a]) < 1e-4f || fabsf(p[a] - N) < 1e-4f;
        CHECK_MSG(on >= 1, "skirt vertex %u at %g %g %g is off every face", i, p[0], p[1], p[2]);
    }
    /* equal faces, equal texels: each face's light-map area within 1% of the others' */
    double area[6] = {0};
    for (uint32_t t = 0; t < m->index_count / 3; ++t) {
        const float *a = m->vertices[m->indices[3 * t]].lm_uv, *b = m->vertices[m->indices[3 * t + 1]].lm_uv,
                    *c = m->vertices[m->indices[3 * t + 2]].lm_uv;
        area[t / (2 * N * N)] += 0.5 * fabs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
    }
    for (int f = 1; f < 6; ++f) CHECK_MSG(fabs(area[f] / area[0] - 1) < 0.01, "face %d: %g against %g", f, area[f], area[0]);
    nacre_mesh_destroy(m);
}

/* Two quads meeting at a 30-degree crease: with the normals split along it (a hard edge: the
 * light jumps there) they get a chart each, so no texel blends the two sides' light; with one
 * averaged normal along it (smooth), one chart across; and one chart when hard edges are let
 * through (the fallback for a mesh of all hard edges). */
static void test_hard_edges(void)
{
    for (int smooth = 0; smooth < 2; ++smooth) {
        const float c = cosf(0.5236f), sn = sinf(0.5236f);
        quad q[2] = {flat_quad(0, 0, 0, 0, 0, 1, 1), flat_quad(0, 0, 0, 0, 0, 1, 1)};
        /* the second quad turned 30 degrees about the x = 1 edge, going on from it */
        for (int v = 0; v < 4; ++v) {
            float x = q[1].p[v][0];
            q[1].p[v][0] = 1 + x * c, q[1].p[v][2] = -x * sn;
        }
        nacre_mesh *m = quads_mesh(q, 2);
        const float n0[3] = {0, 0, 1}, n1[3] = {sn, 0, c}, mid[3] = {sn / 2, 0, (1 + c) / 2};
        for (int v = 0; v < 8; ++v) {
            const bool edge = (v < 4 && (v == 1 || v == 2)) || (v >= 4 && (v == 4 || v == 7));
            memcpy(m->vertices[v].normal, smooth && edge ? mid : v < 4 ? n0 : n1, sizeof n0);
        }
        uint32_t chart[4], n = 0, n_any = 0;
        CHECK(nacre_uv_charts(m, true, chart, &n) && nacre_uv_charts(m, false, chart, &n_any));
        CHECK_MSG(n == (smooth ? 1u : 2u), "%s crease: %u charts", smooth ? "smooth" : "hard", n);
        CHECK_MSG(n_any == 1, "charts across hard edges (the fallback): %u", n_any);
        nacre_mesh_destroy(m);
    }
}

/* TEXCOORD_1 on some primitives only (NaN on the others' vertices, as the glTF loader passes
 * it): the quads with it keep its layout as one piece of the atlas (their light-map UVs are
 * its UVs up to one scale and offset), the rest are charted; nothing overlaps, and `check`
 * says on how many triangles UV1 is. */
static void test_uv1_partial(void)
{
    quad q[3] = {flat_quad(0, 0, 0, 0, 0, 1, 1), flat_quad(2, 0, 0, 0, 0, 1, 1), flat_quad(4, 0, 0, 0, 0, 1, 1)};
    nacre_mesh *m = quads_mesh(q, 3);
    float uv1[12 * 2];
    const float mine[2][4][2] = {{{0, 0.5f}, {0.5f, 0.5f}, {0.5f, 0}, {0, 0}}, {{0.5f, 1}, {1, 1}, {1, 0.5f}, {0.5f, 0.5f}}};
    for (int v = 0; v < 12; ++v)
        for (int k = 0; k < 2; ++k) uv1[2 * v + k] = v < 8 ? mine[v / 4][v % 4][k] : NAN;
    nacre_error err = {0};
    CHECK_MSG(nacre_mesh_lightmap_setup(m, uv1, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(m->lightmap_uv == NACRE_LIGHTMAP_UV_CHARTS, "lightmap_uv %s", nacre_lightmap_uv_name(m->lightmap_uv));
    CHECK(m->uv1_report.present && m->uv1_report.triangles == 4 && m->uv0_report.triangles == 6);
    CHECK_NEAR(m->lightmap_overlap, 0.0, 0.0);
    CHECK(lm_inside(m));
    /* the UV1 quads: lm = s * uv1 + o, one s and o for both (their layout kept) */
    const nacre_vertex *a = &m->vertices[0], *b = &m->vertices[1];
    double s = (b->lm_uv[0] - a->lm_uv[0]) / (uv1[2] - uv1[0]);
    double ox = a->lm_uv[0] - s * uv1[0], oy = a->lm_uv[1] - s * uv1[1], worst = 0;
    for (uint32_t t = 0; t < 4; ++t)
        for (int c = 0; c < 3; ++c) {
            uint32_t v = m->indices[3 * t + c];
            const float *w = &uv1[2 * (v < 8 ? v : 0)];
            if (v >= 8) { worst = 1; continue; } /* a UV1 triangle kept its own vertices */
            worst = fmax(worst, fmax(fabs(m->vertices[v].lm_uv[0] - (s * w[0] + ox)), fabs(m->vertices[v].lm_uv[1] - (s * w[1] + oy))));
        }
    CHECK_MSG(worst < 1e-5, "the UV1 layout moved: %g", worst);
    char text[1024];
    nacre_mesh_summary(m, text, sizeof text);
    CHECK_STR_CONTAINS(text, "UV1 on 4 of the 6 triangles");
    nacre_mesh_destroy(m);
}

/* More separate pieces than one light map holds at the texel floor: refused, with the reason. */
static void test_too_many_pieces(void)
{
    enum { PIECES = 8000 };
    quad *q = malloc(sizeof *q * PIECES);
    for (int i = 0; i < PIECES; ++i) q[i] = flat_quad((float)(2 * (i % 100)), (float)(2 * (i / 100)), 0, 0, 0, 1, 1);
    nacre_mesh *m = quads_mesh(q, PIECES);
    free(q);
    nacre_error err = {0};
    CHECK_MSG(nacre_mesh_lightmap_setup(m, NULL, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(m->lightmap_uv == NACRE_LIGHTMAP_UV_NONE, "lightmap_uv %s", nacre_lightmap_uv_name(m->lightmap_uv));
    CHECK_STR_CONTAINS(m->lightmap_problem, "8000 separate pieces do not fit");
    CHECK_STR_CONTAINS(m->lightmap_problem, "TEXCOORD_1");
    nacre_mesh_destroy(m);
}

/* The shared assets, where present: box01.glb shares about 59% of its UV0 texels. */
static void test_assets(void)
{
    const char *root = getenv("NACRE_SHARED_ASSETS");
    char box[4096];
    snprintf(box, sizeof box, "%s/gltf/box01.glb", root ? root : "../shared/assets");
    struct stat st;
    if (stat(box, &st) != 0) {
        printf("shared assets not found (%s): not checked\n", box);
        return;
    }
    nacre_mesh *m = load(box);
    if (!m) return;
    CHECK_MSG(fabs(m->uv0_report.overlap - 0.59) < 0.02, "box01: UV0 overlap %g", m->uv0_report.overlap);
    CHECK_MSG(m->uv0_report.islands == 6, "box01: %u islands (one per face)", m->uv0_report.islands);
    CHECK(m->lightmap_uv == NACRE_LIGHTMAP_UV_ATLAS && m->lightmap_overlap == 0 && lm_inside(m));
    char text[1024];
    nacre_mesh_summary(m, text, sizeof text);
    CHECK_STR_CONTAINS(text, "lightmap_uv: atlas");
    CHECK_STR_CONTAINS(text, "60.0% of its texels shared");
    nacre_mesh_destroy(m);
}

#ifdef NACRE_TEST_REF
/* The reference keeps its light maps in UV0: light-map mode on an atlas mesh is refused. */
static void test_ref_refusal(void)
{
    nacre_mesh *m = load(fixture("mirrored"));
    nacre_material *mat = nacre_material_create_default(2);
    if (!m || !mat) return;
    nacre_image img = {0};
    nacre_error err = {0};
    nacre_result r = nacre_ref_render(&(nacre_ref_desc){.material = mat, .mesh = m, .width = 8, .height = 8}, &img, &err);
    CHECK(r == NACRE_ERROR_UNSUPPORTED);
    CHECK_STR_CONTAINS(err.message, "light maps use atlas");
    nacre_image_free(&img);
    nacre_material_destroy(mat);
    nacre_mesh_destroy(m);
}
#endif

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_lightmap_uv_analysis");
    NT_RUN(test_overlap);
    NT_RUN(test_islands);
    NT_RUN(test_hand_atlas);
    NT_RUN(test_builtins);
    NT_RUN(test_fixtures);
    NT_RUN(test_charts);
    NT_RUN(test_hard_edges);
    NT_RUN(test_uv1_partial);
    NT_RUN(test_too_many_pieces);
    NT_RUN(test_assets);
#ifdef NACRE_TEST_REF
    NT_RUN(test_ref_refusal);
#endif
    return nt_finish("test_lightmap_uv_analysis");
}
