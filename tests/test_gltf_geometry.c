/* glTF geometry as the specification defines it (tests/data/geo, tools/fixture/gen_geo_fixture.c):
 * triangle strips and fans (indexed and not, the strip's winding rule, restarts dropped), flat
 * normals where NORMAL is absent, a generated UV0 where TEXCOORD_0 is absent, KHR_mesh_quantization,
 * sparse accessors (over a base and over zeros), COLOR_0, a texture's sampler, and the refusal of
 * a required extension nacre lacks (named), and KHR_draco_mesh_compression: decoded where nacre is
 * built with libdraco (tests/data/geo/draco_cube.gltf from tools/fixture/gen_draco_fixture.cpp),
 * else refused by name. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io.h"
#include "nacre/mesh.h"
#include "testlib.h"

static nacre_mesh *load(const char *name)
{
    char rel[256];
    snprintf(rel, sizeof rel, "tests/data/geo/%s", name);
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_load(nt_src(rel), &m, &err);
    CHECK_MSG(r == NACRE_OK && m, "%s: %s", name, err.message);
    return m;
}

/* Twice the signed area's normal of triangle f. */
static void face_normal(const nacre_mesh *m, uint32_t f, double n[3])
{
    const float *a = m->vertices[m->indices[f * 3]].position, *b = m->vertices[m->indices[f * 3 + 1]].position,
                *c = m->vertices[m->indices[f * 3 + 2]].position;
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) e1[k] = (double)b[k] - a[k], e2[k] = (double)c[k] - a[k];
    n[0] = e1[1] * e2[2] - e1[2] * e2[1], n[1] = e1[2] * e2[0] - e1[0] * e2[2], n[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

/* Triangles that face away from their vertices' normals (wound clockwise), and the total area. */
static int backwards(const nacre_mesh *m, double *area)
{
    int bad = 0;
    *area = 0;
    for (uint32_t f = 0; f < m->index_count / 3; f++) {
        double n[3];
        face_normal(m, f, n);
        *area += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int j = 0; j < 3; j++) {
            const float *vn = m->vertices[m->indices[f * 3 + (uint32_t)j]].normal;
            if (n[0] * vn[0] + n[1] * vn[1] + n[2] * vn[2] <= 0) bad++;
        }
    }
    return bad;
}

static void test_strip(void)
{
    nacre_mesh *m = load("strip.gltf");
    if (!m) return;
    double area;
    /* 8 triangles without indices; 10 indexed, of which the 4 that repeat a vertex are dropped */
    CHECK_MSG(m->index_count == 3 * (8 + 6), "strip: %u indices", m->index_count);
    CHECK_MSG(backwards(m, &area) == 0, "strip: triangles wound against the strip rule");
    CHECK_NEAR(area, 0.01 + 0.01 * 3.0 / 4.0, 1e-7); /* the restart skips one of four quads */
    CHECK_NEAR(m->bounds_min[0], 0.15, 1e-6);        /* the node's translation */
    nacre_mesh_destroy(m);
}

static void test_fan(void)
{
    nacre_mesh *m = load("fan.gltf");
    if (!m) return;
    double area;
    CHECK_MSG(m->index_count == 3 * 24, "fan: %u indices", m->index_count);
    CHECK_MSG(backwards(m, &area) == 0, "fan: triangles wound the wrong way");
    CHECK_NEAR(area, 2 * 6 * 0.05 * 0.05 * sin(2 * 3.14159265358979323846 / 12), 1e-7);
    nacre_mesh_destroy(m);
}

/* No NORMAL: every vertex carries its own face's normal (the cube's 8 corners split per face). */
static void test_flat(void)
{
    nacre_mesh *m = load("flat.gltf");
    if (!m) return;
    int bad = 0;
    for (uint32_t f = 0; f < m->index_count / 3; f++) {
        double n[3];
        face_normal(m, f, n);
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int j = 0; j < 3; j++) {
            const float *vn = m->vertices[m->indices[f * 3 + (uint32_t)j]].normal;
            if (fabs((n[0] * vn[0] + n[1] * vn[1] + n[2] * vn[2]) / len - 1.0) > 1e-5) bad++;
        }
    }
    CHECK_MSG(bad == 0, "flat: %d corners whose normal is not their face's", bad);
    CHECK(m->vertex_count >= 36);
    CHECK(!m->uv0_generated);
    nacre_mesh_destroy(m);
}

/* No TEXCOORD_0: loaded, marked, and UV0 made with area on every triangle at one UV unit per
 * 0.1 m (the cube's size), so the light maps get a unique UV. */
static void test_no_uv(void)
{
    nacre_mesh *m = load("no_uv.gltf");
    if (!m) return;
    CHECK(m->uv0_generated);
    int flat_uv = 0;
    for (uint32_t f = 0; f < m->index_count / 3; f++) {
        const float *a = m->vertices[m->indices[f * 3]].uv, *b = m->vertices[m->indices[f * 3 + 1]].uv,
                    *c = m->vertices[m->indices[f * 3 + 2]].uv;
        double cr = ((double)b[0] - a[0]) * ((double)c[1] - a[1]) - ((double)b[1] - a[1]) * ((double)c[0] - a[0]);
        if (fabs(cr) < 1e-6) flat_uv++;
    }
    CHECK_MSG(flat_uv == 0, "no_uv: %d triangles without UV area", flat_uv);
    CHECK_NEAR(m->uv_density_mean[0], 0.1, 1e-5);
    CHECK_NEAR(m->uv_density_mean[1], 0.1, 1e-5);
    CHECK(m->uv_density_uniform);
    CHECK_MSG(m->lightmap_uv != NACRE_LIGHTMAP_UV_NONE, "no_uv: %s", m->lightmap_problem);
    for (uint32_t i = 0; i < m->vertex_count; i++) CHECK(m->vertices[i].tangent[3] == 1.0f); /* unmirrored */
    nacre_mesh_destroy(m);
}

/* KHR_mesh_quantization: SHORT millimetres under a 1/1000 scale, normalized BYTE normals and SHORT
 * UVs read as the float cube's. */
static void test_quantized(void)
{
    nacre_mesh *m = load("quantized.gltf");
    if (!m) return;
    for (int k = 0; k < 3; k++) {
        CHECK_NEAR(m->bounds_min[k], -0.05, 1e-6);
        CHECK_NEAR(m->bounds_max[k], 0.05, 1e-6);
    }
    double worst = 0, uvmax = 0;
    for (uint32_t i = 0; i < m->index_count; i++) { /* the triangles' vertices: not the light-map skirts' */
        const nacre_vertex *v = &m->vertices[m->indices[i]];
        double len = sqrt(v->position[0] * v->position[0] + v->position[1] * v->position[1] + v->position[2] * v->position[2]);
        for (int k = 0; k < 3; k++) worst = fmax(worst, fabs(v->normal[k] - v->position[k] / len));
        uvmax = fmax(uvmax, fmax(v->uv[0], v->uv[1]));
    }
    CHECK_MSG(worst < 0.01, "quantized: normals off the radial direction by %g", worst);
    CHECK_NEAR(uvmax, 0.5 + 0.05 * 4 + 0.05 * 3, 1e-4); /* the oblique projection's largest v */
    nacre_mesh_destroy(m);
}

/* A sparse POSITION over its base raises the centre; a sparse COLOR_0 without a bufferView is zeros
 * but for two red vertices. */
static void test_sparse(void)
{
    nacre_mesh *m = load("sparse.gltf");
    if (!m) return;
    CHECK_NEAR(m->bounds_max[2], 0.02, 1e-7);
    int raised = 0, red = 0, black = 0;
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        const nacre_vertex *v = &m->vertices[i];
        if (v->position[2] > 0.01f) {
            raised++;
            CHECK(fabsf(v->position[0]) < 1e-6f && fabsf(v->position[1]) < 1e-6f);
        }
        if (v->color[0] == 1.0f && v->color[1] == 0.0f && v->color[3] == 1.0f) {
            red++;
            /* vertices 3 and 20 of the 5 x 5 grid */
            CHECK((fabsf(v->position[0] - 0.025f) < 1e-6f && fabsf(v->position[1] - 0.05f) < 1e-6f) ||
                  (fabsf(v->position[0] + 0.05f) < 1e-6f && fabsf(v->position[1] + 0.05f) < 1e-6f));
        } else if (v->color[0] == 0.0f && v->color[3] == 0.0f)
            black++;
    }
    CHECK(raised >= 1);
    CHECK_MSG(red >= 2 && red + black == (int)m->vertex_count, "sparse: %d red, %d zero of %u", red, black,
              m->vertex_count);
    nacre_mesh_destroy(m);

    /* the scene loader keeps the texture's sampler, and the colours */
    nacre_io_gltf_scene s;
    char err[512] = "";
    CHECK_MSG(nacre_io_gltf_scene_load(nt_src("tests/data/geo/sparse.gltf"), &s, err, sizeof err) == 0, "%s", err);
    if (s.material_count == 1) {
        const nacre_io_gltf_texture *t = &s.materials[0].base_color_texture;
        CHECK(t->present);
        CHECK(t->wrap_s == 33071 && t->wrap_t == 33648);
        CHECK(t->mag_filter == 9728 && t->min_filter == 9987);
        CHECK(s.group_count == 1 && s.groups[0].mesh.colors != NULL);
    }
    nacre_io_gltf_scene_free(&s);
}

/* Colour-less files give white vertices (COLOR_0 multiplies the base colour). */
static void test_no_color(void)
{
    nacre_mesh *m = load("fan.gltf");
    if (!m) return;
    for (uint32_t i = 0; i < m->vertex_count; i++)
        CHECK(m->vertices[i].color[0] == 1.0f && m->vertices[i].color[3] == 1.0f);
    nacre_mesh_destroy(m);
}

static void expect_refused(const char *name, const char *needle)
{
    char rel[256];
    snprintf(rel, sizeof rel, "tests/data/geo/%s", name);
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_load(nt_src(rel), &m, &err) == NACRE_ERROR_MESH && m == NULL);
    CHECK_STR_CONTAINS(err.message, name);
    CHECK_STR_CONTAINS(err.message, needle);
    printf("%s: %s\n", name, err.message);
    nacre_io_gltf_scene s;
    char msg[512] = "";
    CHECK(nacre_io_gltf_scene_load(nt_src(rel), &s, msg, sizeof msg) != 0);
    CHECK_STR_CONTAINS(msg, needle);
}

static void test_required(void)
{
    expect_refused("required.gltf", "requires the glTF extension EXT_nacre_test_unknown");
#ifdef NACRE_HAVE_DRACO
    expect_refused("draco.gltf", "the Draco data cannot be decoded"); /* bytes that are not Draco */
#else
    expect_refused("draco.gltf", "KHR_draco_mesh_compression");
    expect_refused("draco_cube.gltf", "KHR_draco_mesh_compression");
#endif
}

#ifdef NACRE_HAVE_DRACO
/* KHR_draco_mesh_compression through libdraco: the cube's 12 triangles, 14-bit positions, flat
 * normals, a UV0 square per face, by both loaders. */
static void test_draco(void)
{
    nacre_mesh *m = load("draco_cube.gltf");
    if (!m) return;
    double area;
    CHECK_MSG(m->index_count == 36, "draco: %u indices", m->index_count);
    CHECK_MSG(backwards(m, &area) == 0, "draco: triangles against their normals");
    CHECK_NEAR(area, 6 * 0.01, 1e-6);
    for (int k = 0; k < 3; k++) {
        CHECK_NEAR(m->bounds_min[k], -0.05, 1e-5);
        CHECK_NEAR(m->bounds_max[k], 0.05, 1e-5);
    }
    int off_axis = 0;
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        const float *n = m->vertices[i].normal;
        if (fmaxf(fabsf(n[0]), fmaxf(fabsf(n[1]), fabsf(n[2]))) < 0.999f) off_axis++;
    }
    CHECK_MSG(off_axis == 0, "draco: %d normals off the cube's axes", off_axis);
    CHECK(!m->uv0_generated && m->lightmap_uv != NACRE_LIGHTMAP_UV_NONE);
    nacre_mesh_destroy(m);
    nacre_io_gltf_scene s;
    char err[512] = "";
    CHECK_MSG(nacre_io_gltf_scene_load(nt_src("tests/data/geo/draco_cube.gltf"), &s, err, sizeof err) == 0, "%s", err);
    CHECK(s.group_count == 1 && s.groups[0].mesh.index_count == 36);
    nacre_io_gltf_scene_free(&s);
}
#endif

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_gltf_geometry");
    NT_RUN(test_strip);
    NT_RUN(test_fan);
    NT_RUN(test_flat);
    NT_RUN(test_no_uv);
    NT_RUN(test_quantized);
    NT_RUN(test_sparse);
    NT_RUN(test_no_color);
    NT_RUN(test_required);
#ifdef NACRE_HAVE_DRACO
    NT_RUN(test_draco);
#endif
    return nt_finish("test_gltf_geometry");
}
