/* The GPU skin pass (engine/gpu/skin.c, shaders/skin.comp) against the CPU posing it replaces
 * (nacre_anim_pose, the reference): positions, normals and tangents read back from the vertex
 * buffer after the pass, light-map skirts included, for the beating heart (morph targets), the
 * fixtures' skin and morph, and with --corpus assimp-testmodels' simple_skin and
 * AnimatedMorphCube (77 where the corpus cache lacks them); the pictures of both paths; the
 * leave-out (a still mesh has no skin buffers and no skin pass) and what a still object skips
 * (no new pose: no skin pass, no light-map rebuild). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/nacre.h"
#include "nacre/scene.h"
#include "render_util.h"
#include "testlib.h"

static nacre_context *ctx;

static nacre_light_shadows g_shadows; /* the light's shadows (test_scene runs both ways) */

static const nacre_frame_desc *frame(void)
{
    static nacre_frame_desc fd;
    fd = (nacre_frame_desc){.camera = {.yaw_deg = 20, .pitch_deg = 15}, .light_count = 1};
    fd.lights[0] = rt_dir_light(35, 40, 1, 1, 1, 1);
    fd.lights[0].shadows = g_shadows;
    return &fd;
}

static const nacre_pass_stats *pass(const nacre_object_stats *o, const char *name)
{
    for (uint32_t i = 0; i < o->pass_count; i++)
        if (!strcmp(o->passes[i].name, name)) return &o->passes[i];
    return NULL;
}

static uint32_t skin_runs(const nacre_renderer *r)
{
    const nacre_pass_stats *p = pass(&nacre_renderer_stats(r)->objects[0], "skin");
    return p ? p->runs : 0;
}

static double extent(const nacre_mesh *m)
{
    double e = 0;
    for (int k = 0; k < 3; k++) e = fmax(e, (double)m->bounds_max[k] - m->bounds_min[k]);
    return e > 0 ? e : 1;
}

/* The largest differences of positions (over the extent), normals and tangents (xyz and w). */
typedef struct diff {
    double pos, nrm, tan;
    uint32_t worst;
} diff;

static diff compare(const nacre_mesh *cpu, const nacre_vertex *gpu)
{
    diff d = {0};
    const double ext = extent(cpu);
    for (uint32_t v = 0; v < cpu->vertex_count; v++) {
        const nacre_vertex *a = &cpu->vertices[v], *b = &gpu[v];
        for (int k = 0; k < 3; k++) {
            double p = fabs((double)a->position[k] - b->position[k]) / ext;
            if (p > d.pos) d.pos = p, d.worst = v;
            d.nrm = fmax(d.nrm, fabs((double)a->normal[k] - b->normal[k]));
        }
        for (int k = 0; k < 4; k++) d.tan = fmax(d.tan, fabs((double)a->tangent[k] - b->tangent[k]));
    }
    return d;
}

/* Every clip of `path` at `steps` times: the GPU's vertices within small tolerances of the CPU's,
 * and the pose must move something (a test of a pass that writes nothing would pass otherwise). */
static void gpu_matches_cpu(const char *path_in, int steps)
{
    char path[1500]; /* nt_src's buffer is reused below */
    snprintf(path, sizeof path, "%s", path_in);
    nacre_error err = {0};
    nacre_mesh *cpu = NULL, *mesh = NULL;
    nacre_anim *a = NULL;
    nacre_material *m = NULL;
    nacre_renderer *r = NULL;
    nacre_vertex *got = NULL;
    CHECK_MSG(nacre_mesh_load(path, &cpu, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(cpu && nacre_mesh_load(path, &mesh, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(mesh && nacre_anim_load(path, cpu, &a, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(nacre_material_load(nt_src("materials/heart.json"), &m, &err) == NACRE_OK, "%s", err.message);
    if (!a || !m) goto done;
    CHECK_MSG(nacre_anim_clip_count(a) > 0, "%s has no clips", path);
    CHECK_MSG(nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = 64, .height = 64},
                                    &r, &err) == NACRE_OK,
              "%s", err.message);
    if (!r) goto done;
    CHECK_MSG(nacre_renderer_attach_anim(r, 0, a, &err) == NACRE_OK, "%s", err.message);
    got = malloc(sizeof *got * cpu->vertex_count);
    diff worst = {0};
    double moved = 0;
    for (uint32_t c = 0; c < nacre_anim_clip_count(a); c++)
        for (int i = 0; i <= steps; i++) {
            const double t0 = nacre_anim_clip_start(a, c), t1 = nacre_anim_clip_end(a, c);
            const double t = t0 + (t1 - t0) * i / steps;
            CHECK_MSG(nacre_anim_pose(a, c, t, cpu, &err) == NACRE_OK, "%s", err.message);
            CHECK_MSG(nacre_renderer_pose_object(r, 0, c, t, &err) == NACRE_OK, "%s", err.message);
            CHECK_MSG(nacre_renderer_render(r, frame(), &err) == NACRE_OK, "%s", err.message);
            CHECK_MSG(nacre_renderer_read_object_vertices(r, 0, got, cpu->vertex_count, &err) == NACRE_OK, "%s",
                      err.message);
            diff d = compare(cpu, got);
            if (d.pos > worst.pos) worst.pos = d.pos, worst.worst = d.worst;
            worst.nrm = fmax(worst.nrm, d.nrm), worst.tan = fmax(worst.tan, d.tan);
            for (uint32_t v = 0; v < cpu->vertex_count; v++)
                for (int k = 0; k < 3; k++)
                    moved = fmax(moved, fabs((double)got[v].position[k] - mesh->vertices[v].position[k]) / extent(cpu));
        }
    printf("%s: %u vertices, GPU - CPU: position %.2g of the extent (vertex %u), normal %.2g, tangent %.2g; moved %.3g\n",
           path, cpu->vertex_count, worst.pos, worst.worst, worst.nrm, worst.tan, moved);
    CHECK_MSG(worst.pos < 1e-5, "%s: GPU positions off by %g of the extent", path, worst.pos);
    CHECK_MSG(worst.nrm < 1e-4, "%s: GPU normals off by %g", path, worst.nrm);
    CHECK_MSG(worst.tan < 1e-4, "%s: GPU tangents off by %g", path, worst.tan);
    CHECK_MSG(moved > 1e-3, "%s: the GPU pose moved nothing", path);
done:
    free(got);
    nacre_renderer_destroy(r);
    nacre_anim_destroy(a);
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
    nacre_mesh_destroy(cpu);
}

static void test_heart_beat(void) { gpu_matches_cpu(nt_src("materials/heart_beat.gltf"), 8); }
static void test_fixture_skin(void) { gpu_matches_cpu(nt_src("tests/data/anim/skin.gltf"), 6); }
static void test_fixture_morph(void) { gpu_matches_cpu(nt_src("tests/data/anim/morph.gltf"), 6); }

/* The pictures: the heart posed by the GPU and by the CPU (uploaded) at the same time of its
 * clip, the light maps following either way. */
static void test_pictures_match(void)
{
    const char *path = nt_src("materials/heart_beat.gltf");
    char file[1024];
    snprintf(file, sizeof file, "%s", path);
    nacre_error err = {0};
    nacre_mesh *cpu = NULL, *mesh = NULL;
    nacre_anim *a = NULL;
    nacre_material *m = NULL;
    nacre_renderer *rg = NULL, *rc = NULL;
    nacre_image ig = {0}, ic = {0};
    CHECK_MSG(nacre_mesh_load(file, &cpu, &err) == NACRE_OK && nacre_mesh_load(file, &mesh, &err) == NACRE_OK, "%s",
              err.message);
    CHECK_MSG(cpu && nacre_anim_load(file, cpu, &a, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(nacre_material_load(nt_src("materials/heart.json"), &m, &err) == NACRE_OK, "%s", err.message);
    if (!a || !m || !mesh) goto done;
    const nacre_renderer_desc d = {.material = m, .mesh = mesh, .width = 128, .height = 128};
    CHECK_MSG(nacre_renderer_create(ctx, &d, &rg, &err) == NACRE_OK && nacre_renderer_create(ctx, &d, &rc, &err) == NACRE_OK,
              "%s", err.message);
    if (!rg || !rc) goto done;
    CHECK_MSG(nacre_renderer_attach_anim(rg, 0, a, &err) == NACRE_OK, "%s", err.message);
    const double t = 0.35 * nacre_anim_clip_end(a, 0) + 0.65 * nacre_anim_clip_start(a, 0);
    CHECK(nacre_renderer_pose_object(rg, 0, 0, t, &err) == NACRE_OK);
    CHECK(nacre_anim_pose(a, 0, t, cpu, &err) == NACRE_OK);
    CHECK(nacre_renderer_update_object_vertices(rc, 0, cpu->vertices, cpu->vertex_count, &err) == NACRE_OK);
    CHECK_MSG(nacre_renderer_render(rg, frame(), &err) == NACRE_OK && nacre_renderer_read_image(rg, &ig, &err) == NACRE_OK,
              "%s", err.message);
    CHECK_MSG(nacre_renderer_render(rc, frame(), &err) == NACRE_OK && nacre_renderer_read_image(rc, &ic, &err) == NACRE_OK,
              "%s", err.message);
    if (ig.rgba && ic.rgba) {
        double worst = 0, covered = 0;
        for (size_t i = 0; i < (size_t)ig.width * ig.height * 4; i++) worst = fmax(worst, fabs(ig.rgba[i] - ic.rgba[i]));
        for (size_t i = 3; i < (size_t)ig.width * ig.height * 4; i += 4) covered += ig.rgba[i];
        printf("heart_beat at %.3f s, GPU pose against CPU pose: largest difference %.3g (of %.0f covered pixels)\n", t,
               worst, covered);
        CHECK_MSG(covered > 1000, "the heart covers %.0f pixels", covered);
        CHECK_MSG(worst < 2e-3, "the two poses' pictures differ by %g", worst);
    }
done:
    nacre_image_free(&ig);
    nacre_image_free(&ic);
    nacre_renderer_destroy(rg);
    nacre_renderer_destroy(rc);
    nacre_anim_destroy(a);
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
    nacre_mesh_destroy(cpu);
}

/* The leave-out, both ways: no animation, no skin buffers and no skin pass; with one, both, and
 * then a frame with no new pose (lights unchanged) runs neither the pass nor a light-map rebuild,
 * while a new pose runs both once. */
static void test_leave_out_and_still(void)
{
    const char *path = nt_src("materials/heart_beat.gltf");
    char file[1024];
    snprintf(file, sizeof file, "%s", path);
    nacre_error err = {0};
    nacre_mesh *mesh = NULL;
    nacre_anim *a = NULL;
    nacre_material *m = NULL;
    nacre_renderer *r = NULL;
    CHECK_MSG(nacre_mesh_load(file, &mesh, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(mesh && nacre_anim_load(file, mesh, &a, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(nacre_material_load(nt_src("materials/heart.json"), &m, &err) == NACRE_OK, "%s", err.message);
    if (!a || !m) goto done;
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = 64, .height = 64}, &r,
                                &err) == NACRE_OK);
    if (!r) goto done;
    const nacre_stats *s = nacre_renderer_stats(r);
    for (int i = 0; i < 2; i++) CHECK(nacre_renderer_render(r, frame(), &err) == NACRE_OK);
    CHECK_MSG(s->objects[0].skin_bytes == 0, "a still mesh has %llu bytes of skin buffers",
              (unsigned long long)s->objects[0].skin_bytes);
    CHECK_MSG(skin_runs(r) == 0 && !pass(&s->objects[0], "skin"), "a still mesh ran a skin pass");
    CHECK_MSG(nacre_renderer_pose_object(r, 0, 0, 0.1, &err) == NACRE_ERROR_INVALID_ARGUMENT,
              "posing an object without an animation is refused");
    CHECK_MSG(nacre_renderer_attach_anim(r, 0, a, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(s->objects[0].skin_bytes > 0, "an animated object's skin buffers are counted");
    const uint32_t lit = s->objects[0].lightmap_updates;
    CHECK(nacre_renderer_pose_object(r, 0, 0, 0.1, &err) == NACRE_OK);
    CHECK(nacre_renderer_render(r, frame(), &err) == NACRE_OK);
    CHECK_MSG(skin_runs(r) == 1 && s->objects[0].lightmap_updates == lit + 1, "a pose: skin %u, light maps +%u",
              skin_runs(r), s->objects[0].lightmap_updates - lit);
    for (int i = 0; i < 3; i++) CHECK(nacre_renderer_render(r, frame(), &err) == NACRE_OK);
    CHECK_MSG(skin_runs(r) == 1 && s->objects[0].lightmap_updates == lit + 1,
              "still frames: the skin pass ran %u times, the light maps %u", skin_runs(r), s->objects[0].lightmap_updates - lit);
    CHECK(nacre_renderer_pose_object(r, 0, 0, 0.2, &err) == NACRE_OK);
    CHECK(nacre_renderer_render(r, frame(), &err) == NACRE_OK);
    CHECK_MSG(skin_runs(r) == 2 && s->objects[0].lightmap_updates == lit + 2, "a second pose: skin %u, light maps +%u",
              skin_runs(r), s->objects[0].lightmap_updates - lit);
    /* A new material rebuilt around the object keeps its skin pass. */
    nacre_material *one = NULL;
    CHECK_MSG(nacre_material_load(nt_src("materials/jelly.json"), &one, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(one && nacre_renderer_set_material(r, 0, one, &err) == NACRE_OK, "%s", err.message);
    if (one) {
        const uint32_t before = skin_runs(r); /* a rebuilt object's pass list starts again */
        CHECK(nacre_renderer_pose_object(r, 0, 0, 0.3, &err) == NACRE_OK);
        CHECK(nacre_renderer_render(r, frame(), &err) == NACRE_OK);
        CHECK_MSG(skin_runs(r) == before + 1, "after a new material the skin pass ran %u times", skin_runs(r) - before);
        nacre_vertex *v = malloc(sizeof *v * mesh->vertex_count);
        CHECK(nacre_anim_pose(a, 0, 0.3, mesh, &err) == NACRE_OK);
        CHECK(nacre_renderer_read_object_vertices(r, 0, v, mesh->vertex_count, &err) == NACRE_OK);
        diff d = compare(mesh, v);
        CHECK_MSG(d.pos < 1e-5, "after a new material the GPU pose is off by %g", d.pos);
        free(v);
    }
    nacre_material_destroy(one);
done:
    nacre_renderer_destroy(r);
    nacre_anim_destroy(a);
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
}

/* Scenes animate: each glTF object with animations (its group of the file, placed by the scene)
 * posed by the skin pass as the CPU poses it, at times past the shorter clip's end (each loops
 * its own); the still sphere beside them runs no skin pass, and builds its light maps once where
 * the light casts no shadows. Where it does, a moving neighbour's shadow may fall on the sphere,
 * so new shadow maps relight it every frame (pass_shadow.c). */
static void test_scene(void)
{
    const bool shadows = g_shadows != NACRE_SHADOWS_OFF;
    nacre_error err = {0};
    nacre_scene *sc = NULL;
    nacre_renderer *r = NULL;
    nacre_anim *anims[8] = {0};
    uint32_t object[8], n = 0;
    CHECK_MSG(nacre_scene_load(nt_src("tests/data/scenes/anim.json"), &sc, &err) == NACRE_OK, "%s", err.message);
    if (!sc) return;
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.scene = sc, .width = 64, .height = 64}, &r, &err) == NACRE_OK);
    if (!r) goto done;
    for (uint32_t i = 0; i < sc->object_count && n < 8; i++) {
        const nacre_scene_object *o = &sc->objects[i];
        if (!o->mesh_path) continue;
        CHECK_MSG(nacre_anim_load_part(o->mesh_path, o->mesh, o->gltf_group, o->placement, &anims[n], &err) == NACRE_OK,
                  "%s: %s", o->name, err.message);
        if (!anims[n]) continue;
        CHECK_MSG(nacre_renderer_attach_anim(r, i, anims[n], &err) == NACRE_OK, "%s", err.message);
        object[n++] = i;
    }
    CHECK_MSG(n == 2, "the scene has %u animated objects, not 2", n);
    nacre_vertex *got = NULL;
    double worst = 0, moved = 0;
    for (int f = 0; f < 5; f++) {
        const double t = 0.3 * f;
        for (uint32_t k = 0; k < n; k++) {
            const double t0 = nacre_anim_clip_start(anims[k], 0), t1 = nacre_anim_clip_end(anims[k], 0);
            const double at = t0 + fmod(t, t1 - t0);
            CHECK(nacre_renderer_pose_object(r, object[k], 0, at, &err) == NACRE_OK);
        }
        CHECK_MSG(nacre_renderer_render(r, frame(), &err) == NACRE_OK, "%s", err.message);
        for (uint32_t k = 0; k < n; k++) {
            nacre_mesh *m = sc->objects[object[k]].mesh;
            const double t0 = nacre_anim_clip_start(anims[k], 0), t1 = nacre_anim_clip_end(anims[k], 0);
            got = realloc(got, sizeof *got * m->vertex_count);
            CHECK(nacre_renderer_read_object_vertices(r, object[k], got, m->vertex_count, &err) == NACRE_OK);
            for (uint32_t v = 0; v < m->vertex_count; v++)
                moved = fmax(moved, fabs((double)got[v].position[1] - m->vertices[v].position[1]));
            CHECK(nacre_anim_pose(anims[k], 0, t0 + fmod(t, t1 - t0), m, &err) == NACRE_OK);
            diff d = compare(m, got);
            worst = fmax(worst, fmax(d.pos, fmax(d.nrm, d.tan)));
        }
    }
    printf("scene anim.json: %u animated objects, GPU - CPU at most %.2g; moved %.3g\n", n, worst, moved);
    CHECK_MSG(worst < 1e-4, "scene: the GPU pose is off by %g", worst);
    CHECK_MSG(moved > 1e-3, "scene: the GPU pose moved nothing");
    free(got);
    const nacre_stats *s = nacre_renderer_stats(r);
    for (uint32_t i = 0; i < s->object_count; i++) {
        const nacre_object_stats *o = &s->objects[i];
        const nacre_pass_stats *p = pass(o, "skin");
        const bool animated = sc->objects[i].mesh_path != NULL;
        CHECK_MSG(animated ? p && p->runs == 5 && o->skin_bytes > 0 : !p && o->skin_bytes == 0,
                  "%s: skin pass %u runs, %llu bytes", o->name, p ? p->runs : 0, (unsigned long long)o->skin_bytes);
        CHECK_MSG(o->lightmap_updates == (animated || shadows ? 5u : 1u),
                  "%s: light maps built %u times in 5 frames, shadows %s", o->name, o->lightmap_updates,
                  shadows ? "on" : "off");
    }
done:
    nacre_renderer_destroy(r);
    for (uint32_t k = 0; k < n; k++) nacre_anim_destroy(anims[k]);
    nacre_scene_destroy(sc);
}

/* assimp-testmodels' skinned and morphing files, from the corpus cache or the package. */
static bool corpus_file(const char *rel, char *out, size_t n)
{
    const char *env = getenv("NACRE_ASSIMP_GLTF2"), *cache = getenv("NACRE_CORPUS_DIR"), *home = getenv("HOME");
    char dirs[3][1100];
    snprintf(dirs[0], sizeof dirs[0], "%.1000s", env ? env : "");
    if (cache && *cache) snprintf(dirs[1], sizeof dirs[1], "%.1000s/assimp-testmodels/usr/share/assimp/models/glTF2", cache);
    else snprintf(dirs[1], sizeof dirs[1], "%.1000s/.cache/nacre/corpus/assimp-testmodels/usr/share/assimp/models/glTF2",
                  home ? home : ".");
    snprintf(dirs[2], sizeof dirs[2], "/usr/share/assimp/models/glTF2");
    for (int i = 0; i < 3; i++) {
        if (!dirs[i][0]) continue;
        snprintf(out, n, "%.1100s/%.300s", dirs[i], rel);
        FILE *f = fopen(out, "rb");
        if (f) return fclose(f), true;
    }
    return false;
}

static int corpus_tried;

static void corpus_case(const char *rel)
{
    char path[1500];
    if (!corpus_file(rel, path, sizeof path)) {
        printf("%s: not in the corpus cache nor installed\n", rel);
        return;
    }
    corpus_tried++;
    gpu_matches_cpu(path, 8);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_skin");
    const bool corpus = argc > 1 && !strcmp(argv[1], "--corpus");
    ctx = rt_context_create();
    if (corpus) {
        NT_CASE("simple_skin", corpus_case("simple_skin/simple_skin.gltf"));
        NT_CASE("AnimatedMorphCube", corpus_case("glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf"));
    } else {
        NT_RUN(test_heart_beat);
        NT_RUN(test_fixture_skin);
        NT_RUN(test_fixture_morph);
        NT_RUN(test_pictures_match);
        NT_RUN(test_leave_out_and_still);
        NT_CASE("test_scene shadows off", { g_shadows = NACRE_SHADOWS_OFF; test_scene(); });
        NT_CASE("test_scene shadows on", { g_shadows = NACRE_SHADOWS_DEFAULT; test_scene(); });
    }
    rt_context_finish(ctx);
    int rc = nt_finish("test_skin");
    if (corpus && rc == 0 && corpus_tried == 0 && nt_cases_run() > 0) return 77;
    return rc;
}
