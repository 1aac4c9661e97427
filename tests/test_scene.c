/* Scenes on the CPU: scene files (tests/data/scenes) with built-in meshes and the glTF fixtures
 * made by tools/fixture/gen_scene_fixture.c, glTF materials bound by name, by extension or from
 * their PBR values, gltf: texture names, KHR_texture_transform, the glTF's lights and camera,
 * light-map sizes from texel density, picking, hostile scene files (each with its exact
 * file:line:col and message), images from memory, and every glTF of ../shared/assets (with
 * --assets, skipped when absent). */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io.h"
#include "nacre/scene.h"
#include "testlib.h"

static const char *scenes_dir(void)
{
    static char dir[4096];
    snprintf(dir, sizeof dir, "%s", nt_src("tests/data/scenes"));
    return dir;
}

static nacre_scene *load(const char *name)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", scenes_dir(), name);
    nacre_scene *s = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_scene_load(path, &s, &err);
    CHECK_MSG(r == NACRE_OK, "%s: %s", name, err.message);
    return s;
}

/* Parses text as "hostile.json" in tests/data/scenes; returns the error message ("" on success). */
static const char *parse_err(const char *text)
{
    static nacre_error err;
    memset(&err, 0, sizeof err);
    nacre_scene *s = NULL;
    nacre_result r = nacre_scene_parse(text, strlen(text), "hostile.json", scenes_dir(), &s, &err);
    if (r == NACRE_OK) {
        nacre_scene_destroy(s);
        return "";
    }
    CHECK(s == NULL);
    return err.message;
}

static const nacre_scene_object *find(const nacre_scene *s, const char *name)
{
    for (uint32_t i = 0; s && i < s->object_count; i++)
        if (!strcmp(s->objects[i].name, name)) return &s->objects[i];
    CHECK_MSG(0, "no object \"%s\"", name);
    return NULL;
}

static bool finite_mesh(const nacre_mesh *m)
{
    for (uint32_t i = 0; i < m->vertex_count; i++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(m->vertices[i].position[k]) || !isfinite(m->vertices[i].normal[k]) ||
                !isfinite(m->vertices[i].tangent[k]))
                return false;
    return true;
}

static void test_three_objects(void)
{
    nacre_scene *s = load("three.json");
    if (!s) return;
    CHECK(s->object_count == 6);
    const nacre_scene_object *heart = find(s, "heart"), *sphere = find(s, "sphere");
    const nacre_scene_object *skin = find(s, "parts.gltf/Skin"), *eyes = find(s, "parts.gltf/Eyes");
    const nacre_scene_object *plain = find(s, "parts.gltf/Plain"), *none = find(s, "parts.gltf/(no material)");
    if (!heart || !sphere || !skin || !eyes || !plain || !none) goto done;
    CHECK(!strcmp(heart->material->name, "heart") && !heart->material_from_gltf && heart->gltf_material == NULL);
    CHECK(!strcmp(sphere->material->name, "skin") && sphere->entry == 1);
    CHECK(!strcmp(skin->material->name, "gltf_skin") && !skin->material_from_gltf && !strcmp(skin->gltf_material, "Skin"));
    CHECK(!strcmp(eyes->material->name, "jelly") && !eyes->material_from_gltf); /* NACRE_materials_layered */
    CHECK(plain->material_from_gltf && plain->material->layer_count == 1 &&
          plain->material->lighting == NACRE_LIGHTING_NORMAL_TAPS);
    CHECK_NEAR(plain->material->layers[0].base_color[1], 0.9, 1e-6);
    CHECK(none->material_from_gltf && none->gltf_material == NULL);
    CHECK(skin->entry == 2 && plain->entry == 2);
    /* Each object owns its material. */
    CHECK(skin->material != eyes->material && heart->material != sphere->material);
    /* gltf_skin takes both of Skin's embedded images. */
    CHECK(skin->texture_count == 2);
    for (uint32_t t = 0; t < skin->texture_count; t++)
        CHECK(skin->textures[t].data && skin->textures[t].size > 8 && !skin->textures[t].path);
    CHECK(!strcmp(skin->textures[0].name, NACRE_GLTF_BASE_COLOR) || !strcmp(skin->textures[1].name, NACRE_GLTF_BASE_COLOR));
    CHECK(!strcmp(skin->material->layers[0].base_path, NACRE_GLTF_BASE_COLOR));
    /* The transforms: the sphere at +0.15 m and 0.8 x its 0.1 m radius. */
    CHECK_NEAR(0.5 * (sphere->mesh->bounds_min[0] + sphere->mesh->bounds_max[0]), 0.15, 1e-4);
    CHECK_NEAR(sphere->mesh->bounds_max[1], 0.08, 1e-4);
    CHECK_NEAR(0.5 * (heart->mesh->bounds_min[0] + heart->mesh->bounds_max[0]), -0.15, 0.01);
    /* Lights and camera from the file. */
    CHECK(s->has_lights && s->frame.light_count == 2 && s->frame.lights[1].type == NACRE_LIGHT_POINT);
    CHECK(s->has_camera && !s->frame.camera.placed && s->frame.camera.yaw_deg == 10);
    CHECK(s->notes[0] == '\0');
    for (uint32_t i = 0; i < s->object_count; i++) CHECK(finite_mesh(s->objects[i].mesh));
    char buf[4096];
    int n = nacre_scene_summary(s, buf, sizeof buf);
    CHECK(n > 0 && n < (int)sizeof buf);
    CHECK_STR_CONTAINS(buf, "6 objects");
    CHECK_STR_CONTAINS(buf, "parts.gltf/Plain");
    CHECK_STR_CONTAINS(buf, "from the glTF's PBR values");
    CHECK_STR_CONTAINS(buf, "gltf:baseColorTexture = embedded");
done:
    nacre_scene_destroy(s);
}

/* Node transforms: Root lifts by 0.02, BodyNode halves the sphere, PlateNode moves +0.15 in x;
 * the entry adds -0.2 in z. */
static void test_gltf_nodes(void)
{
    nacre_scene *s = load("three.json");
    if (!s) return;
    const nacre_scene_object *skin = find(s, "parts.gltf/Skin"), *plain = find(s, "parts.gltf/Plain");
    if (skin && plain) {
        CHECK_NEAR(skin->mesh->bounds_max[1], 0.02 + 0.05, 1e-4);  /* the upper half of a 0.05 m sphere */
        CHECK_NEAR(skin->mesh->bounds_min[1], 0.02, 0.01);
        CHECK_NEAR(0.5 * (skin->mesh->bounds_min[2] + skin->mesh->bounds_max[2]), -0.2, 1e-4);
        CHECK_NEAR(0.5 * (plain->mesh->bounds_min[0] + plain->mesh->bounds_max[0]), 0.15, 1e-4);
        CHECK_NEAR(plain->mesh->bounds_max[0] - plain->mesh->bounds_min[0], 0.1, 1e-5);
        /* The plate faces +Z and stays so: its normals were carried through. */
        CHECK_NEAR(plain->mesh->vertices[0].normal[2], 1.0, 1e-5);
    }
    nacre_scene_destroy(s);
}

/* Light-map sizes: the default density gives the built-in sphere 512; area scales it; 0 keeps
 * the material's. */
static void test_lightmap_size(void)
{
    const char *text = "{ \"nacre_scene\": 1, \"objects\": [\n"
                       "  { \"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\" },\n"
                       "  { \"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\", \"scale\": 4 },\n"
                       "  { \"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\", \"scale\": 0.01 },\n"
                       "  { \"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\", \"texel_density\": 0 },\n"
                       "  { \"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\", \"texel_density\": 350 } ] }";
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_parse(text, strlen(text), "sizes.json", scenes_dir(), &s, &err) == NACRE_OK, "%s", err.message);
    if (!s) return;
    nacre_material *file = NULL;
    CHECK(nacre_material_load(nt_src("materials/skin.json"), &file, &err) == NACRE_OK);
    CHECK(s->objects[0].material->lightmap_size == 512);
    CHECK(s->objects[1].material->lightmap_size == 2048); /* clamped */
    CHECK(s->objects[2].material->lightmap_size == 64);   /* clamped */
    CHECK(file && s->objects[3].material->lightmap_size == file->lightmap_size);
    CHECK(s->objects[4].material->lightmap_size == 128);
    CHECK(s->objects[0].texel_density == NACRE_SCENE_TEXEL_DENSITY && s->objects[3].texel_density == 0);
    nacre_material_destroy(file);
    nacre_scene_destroy(s);
}

/* No lights or camera in the scene file: the .glb's own, placed by its nodes. */
static void test_gltf_frame(void)
{
    nacre_scene *s = load("parts_glb.json");
    if (!s) return;
    CHECK(s->object_count == 4);
    CHECK(s->has_lights && s->frame.light_count == 2);
    const nacre_light *sun = &s->frame.lights[0], *lamp = &s->frame.lights[1];
    CHECK(sun->type == NACRE_LIGHT_DIRECTIONAL && sun->intensity == 2);
    /* The Sun node is turned 45 degrees down about X: its +Z (towards the light) is (0, 0.707, 0.707). */
    CHECK_NEAR(sun->direction[1], 0.70710678, 1e-5);
    CHECK_NEAR(sun->direction[2], 0.70710678, 1e-5);
    CHECK(lamp->type == NACRE_LIGHT_POINT);
    CHECK_NEAR(lamp->position[1], 0.32, 1e-6);
    CHECK_STR_CONTAINS(s->notes, "spot light 1 drawn as a point light");
    CHECK(s->has_camera && s->frame.camera.placed);
    CHECK_NEAR(s->frame.camera.eye[1], 0.07, 1e-6);
    CHECK_NEAR(s->frame.camera.eye[2], 0.6, 1e-6);
    CHECK_NEAR(s->frame.camera.at[2], -0.4, 1e-5);
    CHECK_NEAR(s->frame.camera.fov_deg, 0.6 * 180 / 3.14159265358979, 1e-4);
    /* Unbound Skin is drawn from its PBR values, with the .glb's embedded images. */
    const nacre_scene_object *skin = find(s, "parts.glb/Skin");
    if (skin) {
        CHECK(skin->material_from_gltf && skin->texture_count == 2);
        CHECK_NEAR(skin->material->layers[0].normal_strength, 0.5, 1e-6);
        CHECK(!strcmp(skin->material->layers[0].normal_path, NACRE_GLTF_NORMAL));
    }
    /* The .gltf twin gives the same geometry. */
    nacre_scene *t = load("three.json");
    const nacre_scene_object *twin = t ? find(t, "parts.gltf/Skin") : NULL;
    if (skin && twin) CHECK(skin->mesh->vertex_count == twin->mesh->vertex_count);
    nacre_scene_destroy(t);
    nacre_scene_destroy(s);
}

static void test_texture_transform(void)
{
    const char *ok = "{ \"nacre_scene\": 1, \"objects\": [ { \"mesh\": \"transform_ok.gltf\" }, { \"mesh\": \"parts.gltf\" } ] }";
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_parse(ok, strlen(ok), "tt.json", scenes_dir(), &s, &err) == NACRE_OK, "%s", err.message);
    if (s) {
        const nacre_scene_object *a = find(s, "transform_ok.gltf/Skin"), *b = find(s, "parts.gltf/Skin");
        if (a && b && a->mesh->vertex_count == b->mesh->vertex_count) {
            /* uv' = 2 uv + (0.5, 0) on every vertex */
            double worst = 0;
            for (uint32_t i = 0; i < a->mesh->vertex_count; i++) {
                worst = fmax(worst, fabs(a->mesh->vertices[i].uv[0] - (2 * b->mesh->vertices[i].uv[0] + 0.5)));
                worst = fmax(worst, fabs(a->mesh->vertices[i].uv[1] - 2 * b->mesh->vertices[i].uv[1]));
            }
            CHECK_NEAR(worst, 0, 1e-5);
        }
        /* Plain uses no texture: its UVs are untouched. */
        const nacre_scene_object *p = find(s, "transform_ok.gltf/Plain"), *q = find(s, "parts.gltf/Plain");
        if (p && q) CHECK(p->mesh->vertices[3].uv[0] == q->mesh->vertices[3].uv[0]);
        nacre_scene_destroy(s);
    }
    const char *msg = parse_err("{ \"nacre_scene\": 1, \"objects\": [\n  { \"mesh\": \"transform_bad.gltf\" } ] }");
    CHECK_STR_CONTAINS(msg, "hostile.json:2:3: glTF material 0 ('Skin') of transform_bad.gltf: baseColorTexture and "
                            "normalTexture have different KHR_texture_transform");
}

/* Each hostile file: the exact place and the message. */
static void test_hostile(void)
{
    static char cycle_scene[8192], many[64 * 1024];
    const char *cyc = nt_write_temp("cycle.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}],\n"
                                                  " \"nodes\": [{\"children\": [1]}, {\"children\": [0]}]}");
    snprintf(cycle_scene, sizeof cycle_scene, "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"%s\"}]}", cyc);
    size_t o = (size_t)snprintf(many, sizeof many, "{\"nacre_scene\": 1, \"objects\": [");
    for (int i = 0; i < NACRE_SCENE_MAX_OBJECTS + 1; i++)
        o += (size_t)snprintf(many + o, sizeof many - o, "%s{\"mesh\": \"sphere\", \"material\": \"gltf_skin.json\"}", i ? "," : "");
    snprintf(many + o, sizeof many - o, "]}");
    const char *sphere = "\"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\"";
    char buf[24][600];
    const char *text[24];
    int n = 0;
#define CASE(...) (snprintf(buf[n], sizeof buf[0], __VA_ARGS__), text[n] = buf[n], n++)
    CASE("{\"nacre_scene\": 1, \"bogus\": 1}");
    CASE("{\"nacre_scene\": 1, \"objects\": [{%s, \"colour\": 1}]}", sphere);
    CASE("{\"nacre_scene\": 1, \"objects\": [\n {\"mesh\": \"nope.gltf\"}]}");
    CASE("{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"sphere\", \"material\": \"nope.json\"}]}");
    CASE("{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"parts.gltf\", \"material\": \"gltf_skin.json\", \"materials\": {\"Skin\": \"x.json\"}}]}");
    CASE("{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"parts.gltf\", \"materials\": {\"Skin\": \"gltf_skin.json\",\n \"Teeth\": \"x.json\"}}]}");
    text[n++] = cycle_scene;
    text[n++] = many;
    CASE("{\"nacre_scene\": 1, \"objects\": [{%s, \"translate\": \"x\"}]}", sphere);
    CASE("{\"nacre_scene\": 1, \"objects\": [{%s, \"scale\": 1e999}]}", sphere);
    CASE("{\"nacre_scene\": 1, \"objects\": [{%s}], \"lights\": [%s]}", sphere,
         "{\"yaw\": 1}, {\"yaw\": 2}, {\"yaw\": 3}, {\"yaw\": 4}, {\"yaw\": 5}");
    CASE("{\"nacre_scene\": 2, \"objects\": []}");
    CASE("{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"heart\", \"materials\": {\"Skin\": \"gltf_skin.json\"}}]}");
    CASE("{\"nacre_scene\": 1, \"objects\": [\n  {\"mesh\": \"parts.gltf\", \"materials\": {\"Plain\": \"gltf_skin.json\"}}]}");
    CASE("{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"heart\", \"material\": \"gltf_skin.json\"}]}");
    CASE("{\"nacre_scene\": 1, \"objects\": [{%s}], \"camera\": {\"eye\": [0, 0, 1]}}", sphere);
    CASE("{\"nacre_scene\": 1, \"objects\": [{%s}], \"lights\": [{\"type\": \"point\", \"direction\": [0, 1, 0]}]}", sphere);
    CASE("{\"nacre_scene\": 1, \"objects\": [{%s, \"rotate\": [0, 400, 0]}]}", sphere);
    CASE("{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"duck.obj\"}]}");
    CASE("{\"nacre_scene\": 1, \"objects\": []}");
    CASE("{\"objects\": []}");
    CASE("{\"nacre_scene\": 1, \"objects\": [{%s}], \"lights\": [{\"yaw\": 1, \"shadows\": 1}]}", sphere);
#undef CASE
    static const char *const want[] = {
        "hostile.json:1:20: unknown scene key \"bogus\"",
        "hostile.json:1:95: unknown object key \"colour\"",
        "hostile.json:2:11: mesh \"nope.gltf\": no such file",
        "hostile.json:1:63: material \"nope.json\":",
        "hostile.json:1:85: an object takes \"material\" (one for all) or \"materials\"",
        "hostile.json:2:2: glTF material \"Teeth\" is not in parts.gltf (it has \"Skin\", \"Eyes\", \"Plain\")",
        "node 0 is reached twice: the node graph is not a tree",
        "hostile.json:1:31: too many objects: 257 (the maximum is 256)",
        "hostile.json:1:108: \"translate\" must be an array of 3 numbers",
        "hostile.json:1:104: number out of range: 1e999",
        "hostile.json:1:107: too many lights: 5 (the maximum is 4)",
        "hostile.json:1:17: unsupported scene format version 2 (this build reads version 1)",
        "hostile.json:1:50: \"materials\" binds glTF materials, which built-in mesh \"heart\" does not have",
        "hostile.json:2:3: material \"",
        "hostile.json:1:62: material \"gltf_skin.json\" takes maps from a glTF material",
        "hostile.json:1:108: a placed camera needs both \"eye\" and \"at\"",
        "hostile.json:1:126: a point light has a \"position\", not \"direction\"",
        "hostile.json:1:109: \"rotate\" must be in [-360, 360], got 400",
        "hostile.json:1:41: \"mesh\" must be a built-in mesh (sphere, plane, cube, heart) or a .gltf/.glb file",
        "hostile.json:1:31: \"objects\" is empty",
        "hostile.json:1:1: missing required key \"nacre_scene\"",
        "hostile.json:1:130: expected \"shadows\": true or false, got a number",
    };
    CHECK(n == (int)(sizeof want / sizeof *want));
    for (int i = 0; i < n; i++) {
        const char *msg = parse_err(text[i]);
        CHECK_MSG(strstr(msg, want[i]) != NULL, "case %d: \"%s\" does not contain \"%s\"", i, msg, want[i]);
    }
    /* The gltf: name Plain lacks: the object entry, the material file and the layer. */
    CHECK_STR_CONTAINS(parse_err(text[13]), "layer 0 takes \"gltf:baseColorTexture\", but glTF material 2 ('Plain') of "
                                           "parts.gltf has no baseColorTexture");
    /* The cycle is reported at the mesh value. */
    CHECK_STR_CONTAINS(parse_err(text[6]), "hostile.json:1:41: ");
}

/* A light's "shadows": true, false, or absent (the default, on). */
static void test_light_shadows(void)
{
    const char *text = "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\"}], "
                       "\"lights\": [{\"yaw\": 1, \"shadows\": false}, {\"yaw\": 2, \"shadows\": true}, {\"yaw\": 3}]}";
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_parse(text, strlen(text), "lights.json", scenes_dir(), &s, &err) == NACRE_OK, "%s", err.message);
    if (!s) return;
    CHECK(s->frame.light_count == 3);
    CHECK(s->frame.lights[0].shadows == NACRE_SHADOWS_OFF && s->frame.lights[1].shadows == NACRE_SHADOWS_ON &&
          s->frame.lights[2].shadows == NACRE_SHADOWS_DEFAULT);
    nacre_scene_destroy(s);
}

/* Pixels onto objects: the heart on the left, the sphere on the right, nothing in the corner. */
static void test_pick(void)
{
    const char *text = "{ \"nacre_scene\": 1, \"objects\": [\n"
                       "  { \"mesh\": \"heart\", \"material\": \"../../../materials/heart.json\", \"translate\": [-0.15, 0, 0] },\n"
                       "  { \"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\", \"translate\": [0.15, 0, 0] } ] }";
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_parse(text, strlen(text), "pick.json", scenes_dir(), &s, &err) == NACRE_OK, "%s", err.message);
    if (!s) return;
    nacre_camera cam = {0};
    float vp[16], eye[3];
    const int W = 320, H = 200;
    nacre_camera_eval(&cam, s->bounds_min, s->bounds_max, W, H, vp, eye);
    const float centres[2][3] = {{-0.15f, 0, 0}, {0.15f, 0.05f, 0}};
    for (int i = 0; i < 2; i++) {
        const float *p = centres[i];
        float c[4];
        for (int r = 0; r < 4; r++) c[r] = vp[r] * p[0] + vp[4 + r] * p[1] + vp[8 + r] * p[2] + vp[12 + r];
        float px = (c[0] / c[3] + 1) * 0.5f * W, py = (c[1] / c[3] + 1) * 0.5f * H;
        CHECK_MSG(nacre_scene_pick(s, &cam, W, H, px, py) == i, "object %d at pixel (%g, %g)", i, px, py);
    }
    CHECK(nacre_scene_pick(s, &cam, W, H, 1, 1) == -1);
    CHECK(nacre_scene_pick(s, &cam, 0, H, 1, 1) == -1);
    /* A placed camera looking at the sphere from the right sees it first. */
    nacre_camera placed = {.placed = true, .eye = {1, 0, 0}, .at = {0, 0, 0}};
    CHECK(nacre_scene_pick(s, &placed, W, H, W / 2.0f, H / 2.0f) == 1);
    nacre_scene_destroy(s);
}

/* A placed camera at the orbit's eye, looking at the orbit's centre, is the orbit's view. */
static void test_placed_camera(void)
{
    const float bmin[3] = {-0.1f, -0.1f, -0.1f}, bmax[3] = {0.1f, 0.1f, 0.1f};
    nacre_camera orbit = {.yaw_deg = 30, .pitch_deg = 20, .distance = 0.6f};
    float a[16], b[16], ea[3], eb[3];
    nacre_camera_eval(&orbit, bmin, bmax, 300, 200, a, ea);
    nacre_camera placed = {.placed = true, .eye = {ea[0], ea[1], ea[2]}};
    nacre_camera_eval(&placed, bmin, bmax, 300, 200, b, eb);
    double worst = 0;
    for (int i = 0; i < 16; i++) worst = fmax(worst, fabs(a[i] - b[i]));
    CHECK_NEAR(worst, 0, 1e-4);
    CHECK(eb[0] == ea[0] && eb[1] == ea[1] && eb[2] == ea[2]);
    /* Straight down: the +Z up fallback, no NaN. */
    nacre_camera down = {.placed = true, .eye = {0, 1, 0}, .at = {0, 0, 0}};
    nacre_camera_eval(&down, bmin, bmax, 100, 100, b, eb);
    for (int i = 0; i < 16; i++) CHECK(isfinite(b[i]));
}

static void test_from_object(void)
{
    nacre_mesh *mesh = NULL;
    nacre_material *m = nacre_material_create_default(2);
    CHECK(nacre_mesh_create_builtin("cube", &mesh, NULL) == NACRE_OK);
    nacre_scene *s = NULL;
    CHECK(nacre_scene_from_object(m, mesh, &s, NULL) == NACRE_OK);
    if (s) {
        CHECK(s->object_count == 1 && s->objects[0].material != m && s->objects[0].mesh != mesh);
        CHECK(s->objects[0].material->layer_count == 2 && s->objects[0].mesh->vertex_count == mesh->vertex_count);
        CHECK(!memcmp(s->bounds_min, mesh->bounds_min, sizeof s->bounds_min) && !s->has_lights && !s->has_camera);
        CHECK(!strcmp(s->objects[0].name, "cube") && s->objects[0].texel_density == 0);
    }
    nacre_scene_destroy(s);
    CHECK(nacre_scene_from_object(NULL, mesh, &s, NULL) == NACRE_ERROR_INVALID_ARGUMENT && !s);
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
}

static void test_is_scene(void)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/three.json", scenes_dir());
    CHECK(nacre_scene_file_is_scene(path));
    CHECK(!nacre_scene_file_is_scene(nt_src("materials/heart.json")));
    CHECK(!nacre_scene_file_is_scene(nt_src("tests/data/scenes/none.json")));
    CHECK(!nacre_scene_file_is_scene(scenes_dir()));
    CHECK(!nacre_scene_file_is_scene(nt_write_temp("nested.json", "{\"nacre\": 1, \"x\": {\"nacre_scene\": 1}}")));
    CHECK(nacre_scene_file_is_scene(nt_write_temp("commented.json", "// \"nacre\"\n{ /* { */ \"a\": [1, {\"b\": 2}], \"nacre_scene\": 1 }")));
}

/* Issue 24: a scene is told by its parsed top-level keys whatever comes before them (a 9 KB
 * comment, a long "objects" array: past the 8 KB the check once read); a mesh that is a symlink
 * loop is named so, not "no such file"; UTF-16 is named as such. */
static void test_is_scene_long(void)
{
    static char text[64 * 1024];
    char mat[4200], path[4200];
    snprintf(mat, sizeof mat, "%s", nt_src("materials/heart.json"));
    int n = snprintf(text, sizeof text, "/* ");
    while (n < 9 * 1024) n += snprintf(text + n, sizeof text - (size_t)n, "a long comment, ");
    snprintf(text + n, sizeof text - (size_t)n,
             "*/\n{ \"nacre_scene\": 1, \"objects\": [ { \"mesh\": \"sphere\", \"material\": \"%s\" } ] }\n", mat);
    snprintf(path, sizeof path, "%s", nt_write_temp("long_comment.json", text));
    CHECK(nacre_scene_file_is_scene(path));
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_load(path, &s, &err) == NACRE_OK, "%s", err.message);
    nacre_scene_destroy(s);

    n = snprintf(text, sizeof text, "{ \"objects\": [");
    for (int i = 0; i < 120; i++)
        n += snprintf(text + n, sizeof text - (size_t)n, "%s{ \"mesh\": \"sphere\", \"material\": \"%s\", \"translate\": [%d, 0, 0] }",
                      i ? ", " : "", mat, i);
    CHECK(n > 9 * 1024);
    n += snprintf(text + n, sizeof text - (size_t)n, "], \"nacre_scene\": 1 }");
    CHECK(nacre_scene_file_is_scene(nt_write_temp("key_last.json", text)));
    /* Broken JSON (its last brace gone) still counts by its top-level keys: the scene parser then
     * says what is wrong. */
    text[n - 1] = ' ';
    CHECK(nacre_scene_file_is_scene(nt_write_temp("key_last_broken.json", text)));
    CHECK(!nacre_scene_file_is_scene(nt_write_temp("key_nested_long.json", "{ \"nacre\": 1, \"layers\": [ { \"nacre_scene\": 1 } ] }")));

    /* A mesh that is a symlink loop. */
    char loop[4200];
    snprintf(loop, sizeof loop, "%s", nt_write_temp("loop.gltf", ""));
    remove(loop);
    CHECK(symlink("loop.gltf", loop) == 0);
    snprintf(text, sizeof text, "{ \"nacre_scene\": 1, \"objects\": [ { \"mesh\": \"loop.gltf\" } ] }");
    snprintf(path, sizeof path, "%s", nt_write_temp("loop_scene.json", text));
    CHECK(nacre_scene_load(path, &s, &err) != NACRE_OK && !s);
    CHECK_STR_CONTAINS(err.message, "loop_scene.json:1:");
    CHECK_STR_CONTAINS(err.message, "mesh \"loop.gltf\": Too many levels of symbolic links (a symbolic link loop)");
    remove(loop);
}

/* UTF-16 text, with and without a byte-order mark, either order: named, for scenes and materials. */
static void test_utf16(void)
{
    const char *ascii = "{ \"nacre_scene\": 1, \"objects\": [] }";
    size_t n = strlen(ascii);
    for (int v = 0; v < 4; v++) {
        bool bom = v & 1, big = v & 2;
        char buf[256];
        size_t k = 0;
        if (bom) buf[k++] = big ? '\xFE' : '\xFF', buf[k++] = big ? '\xFF' : '\xFE';
        for (size_t i = 0; i < n; i++) {
            buf[k++] = big ? 0 : ascii[i];
            buf[k++] = big ? ascii[i] : 0;
        }
        nacre_scene *s = NULL;
        nacre_material *m = NULL;
        nacre_error err = {0};
        CHECK(nacre_scene_parse(buf, k, "u16.json", NULL, &s, &err) == NACRE_ERROR_PARSE && !s);
        CHECK_STR_CONTAINS(err.message, big ? "u16.json:1:1: the file is UTF-16 (big-endian)" : "u16.json:1:1: the file is UTF-16 (little-endian)");
        CHECK(nacre_material_parse(buf, k, "u16m.json", NULL, &m, &err) == NACRE_ERROR_PARSE && !m);
        CHECK_STR_CONTAINS(err.message, "u16m.json:1:1: the file is UTF-16");
        CHECK_STR_CONTAINS(err.message, "nacre reads UTF-8");
    }
    /* Plain ASCII is not mistaken for it. */
    nacre_material *m = NULL;
    nacre_error err = {0};
    CHECK(nacre_material_parse("{}", 2, "short.json", NULL, &m, &err) == NACRE_ERROR_PARSE);
    CHECK(strstr(err.message, "UTF-16") == NULL);
}

/* gltf: names in a material file on its own: parsed, kept literally, validated, written back. */
static void test_gltf_names(void)
{
    nacre_material *m = NULL;
    nacre_error err = {0};
    char path[4200];
    snprintf(path, sizeof path, "%s/gltf_skin.json", scenes_dir());
    CHECK_MSG(nacre_material_load(path, &m, &err) == NACRE_OK, "%s", err.message);
    if (m) {
        CHECK(!strcmp(m->layers[0].base_path, NACRE_GLTF_BASE_COLOR) && !strcmp(m->layers[0].normal_path, NACRE_GLTF_NORMAL));
        CHECK(m->layers[0].opacity_source == NACRE_SOURCE_BASE_ALPHA);
        CHECK(nacre_material_validate(m, NULL) == NACRE_OK && nacre_material_uses_gltf(m));
        nacre_material *c = NULL;
        CHECK_MSG(nacre_material_copy(m, scenes_dir(), "copy", &c, &err) == NACRE_OK, "%s", err.message);
        CHECK(c && !strcmp(c->layers[0].base_path, NACRE_GLTF_BASE_COLOR));
        nacre_material_destroy(c);
    }
    nacre_material_destroy(m);
    const char *bad = "{\"nacre\": 1, \"layers\": [{\"base\": \"gltf:sheenColorTexture\"}]}";
    CHECK(nacre_material_parse(bad, strlen(bad), "bad.json", NULL, &m, &err) == NACRE_ERROR_PARSE);
    CHECK_STR_CONTAINS(err.message, "bad.json:1:34: unknown glTF texture \"gltf:sheenColorTexture\"");
    nacre_material *d = nacre_material_create_default(1);
    CHECK(!nacre_material_uses_gltf(d));
    nacre_material_destroy(d);
}

/* Every triangle's winding (counter-clockwise seen from outside) agrees with its vertices'
 * normals. */
static bool faces_out(const nacre_mesh *m)
{
    for (uint32_t i = 0; i + 2 < m->index_count; i += 3) {
        const nacre_vertex *a = &m->vertices[m->indices[i]], *b = &m->vertices[m->indices[i + 1]],
                           *c = &m->vertices[m->indices[i + 2]];
        double e1[3], e2[3], f[3], dot = 0;
        for (int k = 0; k < 3; k++) e1[k] = b->position[k] - a->position[k], e2[k] = c->position[k] - a->position[k];
        f[0] = e1[1] * e2[2] - e1[2] * e2[1], f[1] = e1[2] * e2[0] - e1[0] * e2[2], f[2] = e1[0] * e2[1] - e1[1] * e2[0];
        for (int k = 0; k < 3; k++) dot += f[k] * (a->normal[k] + b->normal[k] + c->normal[k]);
        if (dot < 0) return false;
    }
    return true;
}

/* A negative scale mirrors the object: positions, normals and tangents mirrored, the tangent
 * frame's handedness flipped, the winding swapped so front faces stay counter-clockwise; 0 is
 * refused. */
static void test_mirror(void)
{
    const char *plain = "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"sphere\", \"material\": "
                        "\"../../../materials/skin.json\", \"scale\": [1, 1, 1]}]}";
    const char *mirror = "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"sphere\", \"material\": "
                         "\"../../../materials/skin.json\", \"scale\": [-1, 1, 1]}]}";
    nacre_scene *a = NULL, *b = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_parse(plain, strlen(plain), "plain.json", scenes_dir(), &a, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(nacre_scene_parse(mirror, strlen(mirror), "mirror.json", scenes_dir(), &b, &err) == NACRE_OK, "%s",
              err.message);
    if (a && b) {
        const nacre_mesh *p = a->objects[0].mesh, *q = b->objects[0].mesh;
        CHECK(p->vertex_count == q->vertex_count && p->index_count == q->index_count);
        CHECK(faces_out(p) && faces_out(q));
        size_t off = 0;
        for (uint32_t i = 0; i < p->vertex_count && i < q->vertex_count; i++) {
            const nacre_vertex *u = &p->vertices[i], *v = &q->vertices[i];
            off += fabsf(v->position[0] + u->position[0]) > 1e-6f || fabsf(v->position[1] - u->position[1]) > 1e-6f;
            off += fabsf(v->normal[0] + u->normal[0]) > 1e-5f || fabsf(v->normal[2] - u->normal[2]) > 1e-5f;
            off += fabsf(v->tangent[0] + u->tangent[0]) > 1e-5f || v->tangent[3] != -u->tangent[3];
        }
        CHECK_MSG(off == 0, "%zu vertex members are not the mirror image", off);
        CHECK(q->indices[1] == p->indices[2] && q->indices[2] == p->indices[1]);
    }
    nacre_scene_destroy(a);
    nacre_scene_destroy(b);
    const char *flat = "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"sphere\", \"scale\": [1, 0, 1]}]}";
    CHECK(nacre_scene_parse(flat, strlen(flat), "flat.json", scenes_dir(), &a, &err) == NACRE_ERROR_PARSE);
    CHECK_STR_CONTAINS(err.message, "flat.json:1:");
    CHECK_STR_CONTAINS(err.message, "at least 1e-6 either way, got 0");
}

/* A glTF material without a name: shown as FILE/#N and bound by "#N" (a named one by index too);
 * an empty name binds nothing; a wrong index is refused listing "#N" among the names. */
static void test_unnamed_binding(void)
{
    char src[4300];
    snprintf(src, sizeof src, "%s/parts.gltf", scenes_dir());
    FILE *f = fopen(src, "rb");
    static char text[1 << 20];
    size_t n = f ? fread(text, 1, sizeof text - 1, f) : 0;
    if (f) fclose(f);
    text[n] = '\0';
    char *plain = strstr(text, "{\"name\": \"Plain\", ");
    CHECK_MSG(plain, "parts.gltf has no material named Plain");
    if (!plain) return;
    const size_t cut = strlen("\"name\": \"Plain\", ");
    memmove(plain + 1, plain + 1 + cut, strlen(plain + 1 + cut) + 1); /* material 2 loses its name */
    /* Written elsewhere, so the Eyes' NACRE_materials_layered file is named from the source tree. */
    char *rel = strstr(text, "\"../../../materials/jelly.json\"");
    CHECK_MSG(rel, "parts.gltf's Eyes no longer names ../../../materials/jelly.json");
    if (!rel) return;
    static char fixed[1 << 20];
    snprintf(fixed, sizeof fixed, "%.*s\"%s\"%s", (int)(rel - text), text, nt_src("materials/jelly.json"),
             rel + strlen("\"../../../materials/jelly.json\""));
    const char *gltf = nt_write_temp("unnamed.gltf", fixed);
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", gltf);
    *strrchr(dir, '/') = '\0';
    char scene[9000];
    nacre_error err = {0};
    nacre_scene *s = NULL;
    snprintf(scene, sizeof scene,
             "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"unnamed.gltf\", \"materials\": "
             "{\"#2\": \"%s/../../../materials/heart.json\", \"#0\": \"%s/gltf_skin.json\"}}]}",
             scenes_dir(), scenes_dir());
    CHECK_MSG(nacre_scene_parse(scene, strlen(scene), "unnamed.json", dir, &s, &err) == NACRE_OK, "%s", err.message);
    const nacre_scene_object *plain_obj = s ? find(s, "unnamed.gltf/#2") : NULL, *skin = s ? find(s, "unnamed.gltf/Skin") : NULL;
    if (plain_obj)
        CHECK(!plain_obj->material_from_gltf && plain_obj->gltf_material && !strcmp(plain_obj->gltf_material, "#2") &&
              !strcmp(plain_obj->material->name, "heart"));
    if (skin) CHECK(!skin->material_from_gltf && !strcmp(skin->gltf_material, "Skin")); /* #0 by index */
    nacre_scene_destroy(s);
    s = NULL;
    snprintf(scene, sizeof scene,
             "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"unnamed.gltf\", \"materials\": {\"\": \"%s/gltf_skin.json\"}}]}",
             scenes_dir());
    CHECK(nacre_scene_parse(scene, strlen(scene), "unnamed.json", dir, &s, &err) != NACRE_OK);
    CHECK_STR_CONTAINS(err.message, "\"Skin\", \"Eyes\", \"#2\"");
    nacre_scene_destroy(s);
    s = NULL;
    snprintf(scene, sizeof scene,
             "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"unnamed.gltf\", \"materials\": {\"#7\": \"%s/gltf_skin.json\"}}]}",
             scenes_dir());
    CHECK(nacre_scene_parse(scene, strlen(scene), "unnamed.json", dir, &s, &err) != NACRE_OK);
    CHECK_STR_CONTAINS(err.message, "glTF material \"#7\" is not in unnamed.gltf");
    nacre_scene_destroy(s);
}

/* nacre_io_image_*_mem on the .glb's embedded PNG, and on bytes that are not an image. */
static void test_image_mem(void)
{
    nacre_scene *s = load("parts_glb.json");
    const nacre_scene_object *skin = s ? find(s, "parts.glb/Skin") : NULL;
    const nacre_texture_source *base = NULL;
    for (uint32_t t = 0; skin && t < skin->texture_count; t++)
        if (!strcmp(skin->textures[t].name, NACRE_GLTF_BASE_COLOR)) base = &skin->textures[t];
    CHECK(base && base->data);
    if (base && base->data) {
        int w = 0, h = 0, ch = 0;
        char why[256];
        CHECK(nacre_io_image_info_mem(base->data, base->size, "base", &w, &h, &ch, why, sizeof why) == 0);
        CHECK(w == 4 && h == 4 && ch == 4);
        uint8_t *px = NULL;
        int ow, oh;
        CHECK_MSG(nacre_io_image_load_rgba8_mem(base->data, base->size, "base", 0, 0, &px, &ow, &oh, why, sizeof why) == 0,
                  "%s", why);
        if (px) {
            /* the generator's texel (0, 0) is (180, 110, 90, 255); (3, 0) has alpha 75 */
            CHECK(px[0] == 180 && px[1] == 110 && px[2] == 90 && px[3] == 255 && px[3 * 4 + 3] == 75);
            free(px);
        }
        CHECK(nacre_io_image_load_rgba8_mem(base->data, base->size, "base", 8, 8, &px, &ow, &oh, why, sizeof why) == 0);
        CHECK(ow == 8 && oh == 8);
        free(px);
        CHECK(nacre_io_image_info_mem(base->data, base->size / 2, "cut", &w, &h, &ch, why, sizeof why) != 0 ||
              nacre_io_image_load_rgba8_mem(base->data, base->size / 2, "cut", 0, 0, &px, &ow, &oh, why, sizeof why) != 0);
        CHECK_STR_CONTAINS(why, "cut: ");
    }
    char why[256];
    int w, h, ch;
    CHECK(nacre_io_image_info_mem("hello, world", 12, "junk", &w, &h, &ch, why, sizeof why) != 0);
    CHECK_STR_CONTAINS(why, "junk: cannot read image: not a PNG or JPEG");
    CHECK(nacre_io_image_info_mem(NULL, 0, NULL, &w, &h, &ch, why, sizeof why) != 0);
    CHECK_STR_CONTAINS(why, "embedded image");
    nacre_scene_destroy(s);
}

/* Every glTF of ../shared/assets as a one-object scene: objects and materials, no NaN. */
static void test_shared_assets(void)
{
    const char *root = getenv("NACRE_SHARED_ASSETS");
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/gltf", root ? root : "../shared/assets");
    const char *files[16];
    char paths[16][4400];
    if (strlen(dir) > 3000) return;
    int n = 0;
    DIR *d = opendir(dir);
    if (!d) {
        fprintf(stderr, "test_shared_assets: %s absent, skipped\n", dir);
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)) && n < 16) {
        if (e->d_name[0] == '.') continue;
        size_t len = strlen(e->d_name);
        if (len > 4 && !strcmp(e->d_name + len - 4, ".glb"))
            snprintf(paths[n], sizeof paths[n], "%.3000s/%.500s", dir, e->d_name);
        else
            snprintf(paths[n], sizeof paths[n], "%.3000s/%.500s/%.500s.gltf", dir, e->d_name, e->d_name);
        struct stat st;
        if (stat(paths[n], &st) == 0) files[n] = paths[n], n++;
    }
    closedir(d);
    CHECK(n > 0);
    for (int i = 0; i < n; i++) {
        char text[5000];
        snprintf(text, sizeof text, "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"%s\"}]}", files[i]);
        nacre_scene *s = NULL;
        nacre_error err = {0};
        CHECK_MSG(nacre_scene_parse(text, strlen(text), "asset.json", NULL, &s, &err) == NACRE_OK, "%s: %s", files[i],
                  err.message);
        for (uint32_t k = 0; s && k < s->object_count; k++) {
            const nacre_scene_object *o = &s->objects[k];
            CHECK(o->material && o->mesh && finite_mesh(o->mesh));
            CHECK(nacre_material_validate(o->material, NULL) == NACRE_OK);
            for (uint32_t t = 0; t < o->texture_count; t++) CHECK(o->textures[t].path || o->textures[t].data);
            fprintf(stderr, "  %s: %s, material \"%s\"%s, %u textures\n", files[i], o->name, o->material->name,
                    o->material_from_gltf ? " (PBR)" : "", o->texture_count);
        }
        CHECK(s && s->object_count > 0);
        nacre_scene_destroy(s);
    }
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_scene");
    bool assets = argc > 1 && !strcmp(argv[1], "--assets");
    if (assets) {
        NT_RUN(test_shared_assets);
        return nt_finish("test_scene_assets");
    }
    NT_RUN(test_three_objects);
    NT_RUN(test_gltf_nodes);
    NT_RUN(test_lightmap_size);
    NT_RUN(test_gltf_frame);
    NT_RUN(test_texture_transform);
    NT_RUN(test_hostile);
    NT_RUN(test_pick);
    NT_RUN(test_light_shadows);
    NT_RUN(test_placed_camera);
    NT_RUN(test_from_object);
    NT_RUN(test_is_scene);
    NT_RUN(test_is_scene_long);
    NT_RUN(test_utf16);
    NT_RUN(test_gltf_names);
    NT_RUN(test_image_mem);
    NT_RUN(test_unnamed_binding);
    NT_RUN(test_mirror);
    return nt_finish("test_scene");
}
