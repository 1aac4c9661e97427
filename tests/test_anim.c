/* Skins, morph targets and animations (tests/data/anim from tools/fixture/gen_anim_fixture.c):
 * the default pose in the mesh loader and the scene loader (morph weights from the mesh, the
 * joints at their node transforms, the skinned node's own transform ignored), the channel
 * sampler's known answers (LINEAR, STEP, CUBICSPLINE, slerp along the shorter arc, clamping),
 * clips posed onto the loaded mesh (light-map skirts carried along), and the refusals: another
 * mesh, key times that do not increase. With assimp-testmodels in the corpus cache, its
 * AnimatedMorphCube and simple_skin move when posed. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

#include "anim_sample.h"
#include "io.h"
#include "nacre/anim.h"
#include "nacre/mesh.h"
#include "testlib.h"

static nacre_mesh *load(const char *rel)
{
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_load(nt_src(rel), &m, &err);
    CHECK_MSG(r == NACRE_OK && m, "%s: %s", rel, err.message);
    return m;
}

static nacre_anim *anim_of(const char *rel, const nacre_mesh *m)
{
    nacre_anim *a = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_anim_load(nt_src(rel), m, &a, &err);
    CHECK_MSG(r == NACRE_OK && a, "%s: %s", rel, err.message);
    return a;
}

static uint32_t clip_named(const nacre_anim *a, const char *name)
{
    for (uint32_t c = 0; c < nacre_anim_clip_count(a); c++)
        if (!strcmp(nacre_anim_clip_name(a, c), name)) return c;
    CHECK_MSG(0, "no clip named %s", name);
    return 0;
}

/* The highest z of the vertices at x = 0.1 (the morph's lifted edge) and the lowest elsewhere. */
static void morph_edge(const nacre_mesh *m, double *lifted, double *still)
{
    *lifted = -1, *still = 1;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        const float *p = m->vertices[v].position;
        if (fabs(p[0] - 0.1) < 1e-6) *lifted = fmax(*lifted, p[2]);
        else if (fabs(p[0]) < 1e-6) *still = fmin(*still, p[2]);
    }
}

static void test_default_morph(void)
{
    nacre_mesh *m = load("tests/data/anim/morph.gltf");
    if (!m) return;
    double lifted, still;
    morph_edge(m, &lifted, &still);
    CHECK_NEAR(lifted, 0.5 * 0.04, 1e-7); /* mesh.weights [0.5] */
    CHECK_NEAR(still, 0, 1e-9);
    nacre_mesh_destroy(m);
}

/* The skin's six vertices as the file's node transforms place them: the child joint's 90 degree
 * turn about z at x = 0.1 takes (0.2, y) to (0.1 - y, 0.1) and (0.1, y) half way. */
static const double SKIN_REST[6][3] = {{0, 0, 0}, {0, 0.05, 0}, {0.1, 0, 0}, {0.075, 0.025, 0}, {0.1, 0.1, 0}, {0.05, 0.1, 0}};
static const double SKIN_FLAT[6][3] = {{0, 0, 0}, {0, 0.05, 0}, {0.1, 0, 0}, {0.1, 0.05, 0}, {0.2, 0, 0}, {0.2, 0.05, 0}};

/* Every one of n positions (stride floats apart) is one of want's six, and each of those is met. */
static void check_positions(const float *pos, size_t stride, uint32_t n, const double want[6][3], const char *what)
{
    int met[6] = {0}, stray = 0;
    for (uint32_t v = 0; v < n; v++) {
        const float *p = pos + stride * v;
        int hit = -1;
        for (int k = 0; k < 6; k++)
            if (fabs(p[0] - want[k][0]) < 1e-6 && fabs(p[1] - want[k][1]) < 1e-6 && fabs(p[2] - want[k][2]) < 1e-6) hit = k;
        if (hit < 0) stray++;
        else met[hit] = 1;
    }
    CHECK_MSG(stray == 0, "%s: %d vertices not where the skin puts them", what, stray);
    for (int k = 0; k < 6; k++) CHECK_MSG(met[k], "%s: no vertex at (%g, %g, %g)", what, want[k][0], want[k][1], want[k][2]);
}

static void test_default_skin(void)
{
    nacre_mesh *m = load("tests/data/anim/skin.gltf");
    if (!m) return;
    /* the triangles' vertices (the skirts after them extrapolate past the border) */
    const uint32_t skirt_vertices = 2 * (m->lm_index_count - m->index_count) / 6;
    CHECK_MSG(skirt_vertices > 0, "skin.gltf has TEXCOORD_1 and so light-map skirts");
    check_positions(m->vertices[0].position, sizeof(nacre_vertex) / sizeof(float), m->vertex_count - skirt_vertices,
                    SKIN_REST, "mesh loader");
    nacre_mesh_destroy(m);
    /* The scene loader reads the same pose. */
    nacre_io_gltf_scene s;
    char msg[512];
    CHECK_MSG(nacre_io_gltf_scene_load(nt_src("tests/data/anim/skin.gltf"), &s, msg, sizeof msg) == 0, "%s", msg);
    if (s.group_count == 1) check_positions(s.groups[0].mesh.positions, 3, s.groups[0].mesh.vertex_count, SKIN_REST, "scene");
    nacre_io_gltf_scene_free(&s);
}

static nacre_io_gltf_channel channel(int path, int interp, uint32_t keys, uint32_t comps, float *t, float *v)
{
    return (nacre_io_gltf_channel){.node = 0, .path = path, .interpolation = interp, .key_count = keys, .comps = comps,
                                   .times = t, .values = v};
}

static void test_sample_linear_step(void)
{
    float t[3] = {1, 2, 4}, v[3] = {10, 20, 0}, o;
    nacre_io_gltf_channel c = channel(NACRE_IO_PATH_WEIGHTS, NACRE_IO_INTERP_LINEAR, 3, 1, t, v);
    nacre_anim_sample(&c, 0.0, &o);
    CHECK_NEAR(o, 10, 0); /* before the first key: its value */
    nacre_anim_sample(&c, 1.25, &o);
    CHECK_NEAR(o, 12.5, 1e-5);
    nacre_anim_sample(&c, 3.0, &o);
    CHECK_NEAR(o, 10, 1e-5);
    nacre_anim_sample(&c, 9.0, &o);
    CHECK_NEAR(o, 0, 0); /* after the last: its value */
    c.interpolation = NACRE_IO_INTERP_STEP;
    nacre_anim_sample(&c, 1.99, &o);
    CHECK_NEAR(o, 10, 0);
    nacre_anim_sample(&c, 2.0, &o);
    CHECK_NEAR(o, 20, 0);
    nacre_anim_sample(&c, 3.9, &o);
    CHECK_NEAR(o, 20, 0);
}

static void test_sample_cubic(void)
{
    /* keys at 0 and 2 s: value 0 with out-tangent 1, value 1 with in-tangent 0 (per second) */
    float t[2] = {0, 2}, v[6] = {0, 0, 1, 0, 1, 0}, o;
    nacre_io_gltf_channel c = channel(NACRE_IO_PATH_WEIGHTS, NACRE_IO_INTERP_CUBICSPLINE, 2, 1, t, v);
    /* s = 0.5: h10 dt m0 + h01 p1 = 0.125 * 2 * 1 + 0.5 */
    nacre_anim_sample(&c, 1.0, &o);
    CHECK_NEAR(o, 0.75, 1e-6);
    nacre_anim_sample(&c, 2.0, &o);
    CHECK_NEAR(o, 1.0, 1e-6);
    nacre_anim_sample(&c, 0.0, &o);
    CHECK_NEAR(o, 0.0, 1e-6);
}

static void test_sample_rotation(void)
{
    const float s = (float)sqrt(0.5);
    float t[2] = {0, 1}, v[8] = {0, 0, 0, 1, 0, 0, s, s}, q[4];
    nacre_io_gltf_channel c = channel(NACRE_IO_PATH_ROTATION, NACRE_IO_INTERP_LINEAR, 2, 4, t, v);
    /* half of a 90 degree turn is 45 degrees: (0, 0, sin 22.5, cos 22.5), which a plain lerp misses */
    nacre_anim_sample(&c, 0.5, q);
    CHECK_NEAR(q[2], sin(PI / 8), 1e-6);
    CHECK_NEAR(q[3], cos(PI / 8), 1e-6);
    nacre_anim_sample(&c, 0.25, q);
    CHECK_NEAR(q[2], sin(PI / 16), 1e-6);
    /* -q is the same turn: the shorter arc still passes 45 degrees */
    v[6] = -s, v[7] = -s;
    nacre_anim_sample(&c, 0.5, q);
    CHECK_NEAR(fabs(q[2]), sin(PI / 8), 1e-6);
    CHECK_NEAR(fabs(q[3]), cos(PI / 8), 1e-6);
}

static void test_pose_morph(void)
{
    nacre_mesh *m = load("tests/data/anim/morph.gltf");
    nacre_anim *a = m ? anim_of("tests/data/anim/morph.gltf", m) : NULL;
    if (!a) goto done;
    CHECK(nacre_anim_clip_count(a) == 3);
    nacre_error err = {0};
    double lifted, still;
    static const struct {
        const char *clip;
        double t, weight;
    } cases[] = {{"open", 0.25, 0.25}, {"open", 5, 1}, {"cubic", 0.5, 0.75}, {"step", 0.6, 0.8}, {"step", 0.1, 0.2}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        CHECK_MSG(nacre_anim_pose(a, clip_named(a, cases[i].clip), cases[i].t, m, &err) == NACRE_OK, "%s", err.message);
        morph_edge(m, &lifted, &still);
        CHECK_MSG(fabs(lifted - 0.04 * cases[i].weight) < 1e-6, "%s at %g s: edge at %g, want %g", cases[i].clip, cases[i].t,
                  lifted, 0.04 * cases[i].weight);
        CHECK_NEAR(still, 0, 1e-9);
    }
    CHECK_NEAR(nacre_anim_clip_end(a, clip_named(a, "open")), 1.0, 1e-9);
    CHECK(nacre_anim_pose(a, 7, 0, m, &err) == NACRE_ERROR_INVALID_ARGUMENT);
done:
    nacre_anim_destroy(a);
    nacre_mesh_destroy(m);
}

/* Every skirt vertex lies in the plane of the triangle it extends: the posed triangles' planes. */
static int skirts_off_plane(const nacre_mesh *m)
{
    int off = 0;
    for (uint32_t k = m->index_count; k + 6 <= m->lm_index_count; k += 6) {
        const uint32_t ia = m->indices[k], ib = m->indices[k + 1];
        uint32_t ic = UINT32_MAX;
        for (uint32_t t = 0; t < m->index_count && ic == UINT32_MAX; t += 3)
            for (int c = 0; c < 3; c++)
                if (m->indices[t + (uint32_t)c] == ia && m->indices[t + (uint32_t)(c + 1) % 3] == ib)
                    ic = m->indices[t + (uint32_t)(c + 2) % 3];
        if (ic == UINT32_MAX) {
            off++;
            continue;
        }
        const float *a = m->vertices[ia].position, *b = m->vertices[ib].position, *c = m->vertices[ic].position;
        double e1[3], e2[3], n[3];
        for (int j = 0; j < 3; j++) e1[j] = (double)b[j] - a[j], e2[j] = (double)c[j] - a[j];
        n[0] = e1[1] * e2[2] - e1[2] * e2[1], n[1] = e1[2] * e2[0] - e1[0] * e2[2], n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (uint32_t s = 0; s < 2; s++) {
            const float *p = m->vertices[m->indices[k + 2 + 3 * s]].position;
            double d = 0;
            for (int j = 0; j < 3; j++) d += n[j] / len * ((double)p[j] - a[j]);
            if (fabs(d) > 1e-6) off++;
        }
    }
    return off;
}

static void test_pose_skin(void)
{
    nacre_mesh *m = load("tests/data/anim/skin.gltf");
    nacre_anim *a = m ? anim_of("tests/data/anim/skin.gltf", m) : NULL;
    if (!a) goto done;
    nacre_error err = {0};
    const uint32_t tri_vertices = m->vertex_count - 2 * (m->lm_index_count - m->index_count) / 6;
    float rest_skirt[3];
    memcpy(rest_skirt, m->vertices[m->vertex_count - 1].position, sizeof rest_skirt);
    /* "bend" starts unturned: the strip lies flat along x */
    CHECK_MSG(nacre_anim_pose(a, clip_named(a, "bend"), 0.0, m, &err) == NACRE_OK, "%s", err.message);
    check_positions(m->vertices[0].position, sizeof(nacre_vertex) / sizeof(float), tri_vertices, SKIN_FLAT, "bend at 0 s");
    CHECK_MSG(skirts_off_plane(m) == 0, "skirts left behind by the pose");
    /* and ends at the file's own turn */
    CHECK(nacre_anim_pose(a, clip_named(a, "bend"), 1.0, m, &err) == NACRE_OK);
    check_positions(m->vertices[0].position, sizeof(nacre_vertex) / sizeof(float), tri_vertices, SKIN_REST, "bend at 1 s");
    CHECK_NEAR(m->vertices[m->vertex_count - 1].position[0], rest_skirt[0], 1e-6);
    CHECK_NEAR(m->vertices[m->vertex_count - 1].position[1], rest_skirt[1], 1e-6);
    for (uint32_t v = 0; v < m->vertex_count; v++) CHECK_NEAR(m->vertices[v].normal[2], 1.0, 1e-5); /* turned about z */
done:
    nacre_anim_destroy(a);
    nacre_mesh_destroy(m);
}

/* One text replacement (once) in a file's text; false where `from` is not there. */
static bool replace_once(char *text, size_t cap, const char *from, const char *to)
{
    char *at = strstr(text, from);
    CHECK_MSG(at != NULL, "morph.gltf has no \"%s\"", from);
    if (!at || strlen(text) - strlen(from) + strlen(to) >= cap) return false;
    memmove(at + strlen(to), at + strlen(from), strlen(at + strlen(from)) + 1);
    memcpy(at, to, strlen(to));
    return true;
}

/* morph.gltf with `from` replaced by `to` (and `from2` by `to2` when given), loaded as a mesh,
 * then refused by nacre_anim_load with `why` in its message. */
static void refused_edit(const char *from, const char *to, const char *from2, const char *to2, const char *why)
{
    enum { CAP = 1 << 16 };
    FILE *f = fopen(nt_src("tests/data/anim/morph.gltf"), "rb");
    char *text = calloc(1, CAP);
    size_t n = f && text ? fread(text, 1, CAP / 2, f) : 0;
    if (f) fclose(f);
    if (n && replace_once(text, CAP, from, to) && (!from2 || replace_once(text, CAP, from2, to2))) {
        char path[1024];
        snprintf(path, sizeof path, "%s", nt_write_temp("anim_refused.gltf", text));
        nacre_mesh *m = NULL;
        nacre_anim *a = NULL;
        nacre_error err = {0};
        CHECK_MSG(nacre_mesh_load(path, &m, &err) == NACRE_OK, "%s", err.message);
        CHECK_MSG(m && nacre_anim_load(path, m, &a, &err) == NACRE_ERROR_MESH && !a, "%s: loaded", why);
        CHECK_STR_CONTAINS(err.message, why);
        nacre_anim_destroy(a);
        nacre_mesh_destroy(m);
    }
    free(text);
}

static void test_refused_channels(void)
{
    refused_edit("\"path\": \"weights\"", "\"path\": \"colour\"", NULL, NULL,
                 "target path 'colour' is not one glTF 2.0 animates");
    /* the step clip's two values are too few for a cubic spline's tangents */
    refused_edit("\"STEP\"", "\"CUBICSPLINE\"", NULL, NULL, "animation 2 channel 0: 2 output numbers for 2 keys (expected 6)");
    refused_edit("\"STEP\"", "\"SMOOTH\"", NULL, NULL, "interpolation 'SMOOTH' is not LINEAR, STEP or CUBICSPLINE");
    refused_edit("\"target\": {\"node\": 0", "\"target\": {\"node\": 7", NULL, NULL, "target node 7 does not exist");
    refused_edit("[{\"sampler\": 0", "[{\"sampler\": 3", NULL, NULL, "sampler 3 does not exist");
    /* a second node: with a matrix it cannot be moved; without a mesh it has no weights */
    refused_edit("\"nodes\": [{\"mesh\": 0}]", "\"nodes\": [{\"mesh\": 0}, {\"matrix\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]",
                 "{\"node\": 0, \"path\": \"weights\"}", "{\"node\": 1, \"path\": \"translation\"}",
                 "node 1 has a matrix, which glTF does not let an animation target");
    refused_edit("\"nodes\": [{\"mesh\": 0}]", "\"nodes\": [{\"mesh\": 0}, {}]", "{\"node\": 0, \"path\": \"weights\"}",
                 "{\"node\": 1, \"path\": \"weights\"}", "node 1 has no morph targets to weigh");
}

static void test_refusals(void)
{
    nacre_mesh *heart = NULL;
    nacre_anim *a = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("heart", &heart, &err) == NACRE_OK);
    CHECK(nacre_anim_load(nt_src("tests/data/anim/morph.gltf"), heart, &a, &err) == NACRE_ERROR_MESH && !a);
    CHECK_STR_CONTAINS(err.message, "not the mesh of this file");
    nacre_mesh_destroy(heart);
    /* key times that go back: the file is refused with the channel named */
    FILE *f = fopen(nt_src("tests/data/anim/morph.gltf"), "rb");
    char *text = calloc(1, 1 << 16);
    size_t n = f && text ? fread(text, 1, (1 << 16) - 1, f) : 0;
    if (f) fclose(f);
    CHECK(n > 0);
    /* the "open" clip's keys read from the "cubic" clip's output (0, 0, 2, ...): times that repeat */
    char *at = text ? strstr(text, "{\"input\": 5, \"output\": 6}") : NULL;
    CHECK(at != NULL);
    if (at) {
        at[10] = '8';
        char path[1024];
        snprintf(path, sizeof path, "%s", nt_write_temp("anim_bad_times.gltf", text));
        nacre_mesh *m = NULL;
        /* the mesh loader reads no animations; the animation loader refuses them */
        CHECK_MSG(nacre_mesh_load(path, &m, &err) == NACRE_OK, "%s", err.message);
        CHECK(m && nacre_anim_load(path, m, &a, &err) == NACRE_ERROR_MESH && !a);
        CHECK_STR_CONTAINS(err.message, "animation 0 channel 0: key times must increase");
        nacre_mesh_destroy(m);
    }
    free(text);
}

/* Real files: assimp-testmodels' AnimatedMorphCube (weights) and simple_skin (a joint's rotation). */
static void test_corpus(void)
{
    const char *home = getenv("HOME");
    char dir[1024], path[1200];
    snprintf(dir, sizeof dir, "%s/.cache/nacre/corpus/assimp-testmodels/usr/share/assimp/models/glTF2", home ? home : ".");
    static const char *const files[] = {"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf",
                                        "simple_skin/simple_skin.gltf"};
    for (size_t i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        FILE *f = fopen(path, "rb");
        if (!f) {
            fprintf(stderr, "%s not in the corpus cache: not tried\n", files[i]);
            continue;
        }
        fclose(f);
        nacre_mesh *m = NULL;
        nacre_anim *a = NULL;
        nacre_error err = {0};
        CHECK_MSG(nacre_mesh_load(path, &m, &err) == NACRE_OK, "%s", err.message);
        CHECK_MSG(m && nacre_anim_load(path, m, &a, &err) == NACRE_OK, "%s", err.message);
        if (a && nacre_anim_clip_count(a) > 0) {
            nacre_vertex *rest = malloc(sizeof *rest * m->vertex_count);
            memcpy(rest, m->vertices, sizeof *rest * m->vertex_count);
            /* 30% in: simple_skin is back at rest half way */
            double mid = 0.7 * nacre_anim_clip_start(a, 0) + 0.3 * nacre_anim_clip_end(a, 0), moved = 0;
            CHECK_MSG(nacre_anim_pose(a, 0, mid, m, &err) == NACRE_OK, "%s", err.message);
            for (uint32_t v = 0; v < m->vertex_count; v++)
                for (int k = 0; k < 3; k++) moved = fmax(moved, fabs(m->vertices[v].position[k] - rest[v].position[k]));
            CHECK_MSG(moved > 1e-3, "%s: nothing moved at %g s", files[i], mid);
            CHECK_MSG(skirts_off_plane(m) == 0, "%s: skirts left behind", files[i]);
            free(rest);
        } else
            CHECK_MSG(0, "%s: no clips", files[i]);
        nacre_anim_destroy(a);
        nacre_mesh_destroy(m);
    }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_anim");
    NT_RUN(test_default_morph);
    NT_RUN(test_default_skin);
    NT_RUN(test_sample_linear_step);
    NT_RUN(test_sample_cubic);
    NT_RUN(test_sample_rotation);
    NT_RUN(test_pose_morph);
    NT_RUN(test_pose_skin);
    NT_RUN(test_refusals);
    NT_RUN(test_refused_channels);
    NT_RUN(test_corpus);
    return nt_finish("test_anim");
}
