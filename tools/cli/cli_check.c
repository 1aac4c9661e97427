/* nacre check MATERIAL [--mesh MESH]: parse, validate, summarize; with a mesh, also what its UV
 * sets hold and which one the light maps use. nacre check SCENE: the scene file, every mesh and
 * material it names, and the scene's summary. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_progress.h"
#include "nacre/scene.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: nacre check MATERIAL [--mesh MESH] [--progress]\n"
               "       nacre check --mesh MESH\n"
               "       nacre check SCENE\n"
               "\n"
               "Validates a material file (syntax, keys, types, ranges, textures) and prints a\n"
               "summary: layers, depths, textures, lighting mode. Errors are printed as\n"
               "file:line:col: message, with exit status 1.\n"
               "\n"
               "  --mesh MESH   a built-in mesh (sphere, plane, cube, heart) or a .gltf/.glb file:\n"
               "                also report its UV sets (islands, texels shared) and which one the\n"
               "                light maps use (lightmap_uv: uv0, uv1 or atlas); a mesh that cannot\n"
               "                have unique light maps fails the check with a material in\n"
               "                light-map mode; with a material in light-map mode, how the light\n"
               "                maps cover their triangles on the device (conservative or skirts),\n"
               "                the texels per pixel of render's default 512x512 view, and with a .gltf/.glb\n"
               "                file the light-map size render gives it (the smallest at which\n"
               "                the view's median pixel covers a texel)\n"
               "  --progress    progress lines on stderr for work past two seconds even when stderr\n"
               "                is not a terminal (on a terminal they are printed anyway)\n"
               "\n"
               "A scene file (docs/scenes.md; its top-level object has \"nacre_scene\") is checked\n"
               "with every mesh, glTF file and material it names; the summary lists its objects,\n"
               "their materials, light maps (sized for a 512x512 picture, as render does by\n"
               "default) and glTF textures, the lights and the camera.\n");
}

/* Light-map sizes are reported for nacre render's default picture. */
#define CHECK_SIZE 512

/* How fine the light maps are against the pixels of render's default picture (issue 21 point 2). */
static void print_footprint(nacre_result r, const nacre_texel_footprint *f)
{
    if (r != NACRE_OK || !f->pixels) return;
    printf("lighting detail in render's default view (%dx%d, yaw 0, pitch 15): %.2f light-map texels per pixel "
           "(median of %u pixels; 10%%: %.2f, 90%%: %.2f; along each pixel's coarsest axis %.2f)\n",
           CHECK_SIZE, CHECK_SIZE, f->median, f->pixels, f->p10, f->p90, f->min_axis_median);
}

/* How the light maps cover their triangles on the device render would pick ($NACRE_DEVICE):
 * docs/technique.md, "Light-map coverage". No device is no fault of the files checked. */
static void print_coverage(void)
{
    nacre_context *ctx = NULL;
    nacre_error err = {0};
    if (nacre_context_create(&(nacre_context_desc){0}, &ctx, &err) != NACRE_OK) {
        printf("light-map coverage: not known here (%s); render chooses on its device\n", err.message);
        return;
    }
    printf("light-map coverage on %s: %s (%s)\n", nacre_context_device_name(ctx), nacre_context_lightmap_coverage(ctx),
           nacre_context_lightmap_coverage_reason(ctx));
    nacre_context_destroy(ctx);
}

/* The mesh report; a mesh without unique light maps fails beside a light-map material. */
static int check_mesh(const char *name, const nacre_material *m)
{
    nacre_error err = {0};
    nacre_mesh *mesh = NULL;
    cli_scene scene = cli_scene_defaults(0, 0);
    scene.mesh = name;
    cli_progress_stage("loading mesh %s (its UV sets, the light-map UV)", name);
    if (cli_scene_mesh(&scene, &mesh, &err) != NACRE_OK) {
        cli_material_error(&err);
        return CLI_FAIL;
    }
    int n = nacre_mesh_summary(mesh, NULL, 0);
    char *buf = malloc((size_t)n + 1);
    if (buf) {
        nacre_mesh_summary(mesh, buf, (size_t)n + 1);
        fputs(buf, stdout);
        free(buf);
    }
    int rc = CLI_OK;
    /* A file's animations, for render --animate and view; a broken one fails the check. */
    nacre_anim *anim = NULL;
    if (!nacre_mesh_is_builtin(name) && nacre_anim_load(name, mesh, &anim, &err) != NACRE_OK) {
        cli_error("check: %s", err.message);
        rc = CLI_FAIL;
    }
    for (uint32_t c = 0; c < nacre_anim_clip_count(anim); c++)
        printf("  animation %u: \"%s\", %.3g to %.3g s (render --animate --clip %u)\n", c, nacre_anim_clip_name(anim, c),
               nacre_anim_clip_start(anim, c), nacre_anim_clip_end(anim, c), c);
    nacre_anim_destroy(anim);
    if (m && nacre_material_uses_gltf(m)) {
        /* As nacre render refuses it: the glTF maps exist only on a glTF object of a scene. */
        cli_error("check: %s takes maps from a glTF material (\"gltf:...\"), which mesh %s does not give it: use "
                  "the material on a glTF object in a scene (docs/scenes.md)",
                  m->path ? m->path : "the material", name);
        rc = CLI_FAIL;
    } else if (nacre_material_uses_lightmaps(m) && mesh->lightmap_uv == NACRE_LIGHTMAP_UV_NONE) {
        cli_error("check: %s cannot have unique light maps, which %s (lighting \"lightmap\") needs: %s", name,
                  m->path ? m->path : "the material", mesh->lightmap_problem);
        rc = CLI_FAIL;
    } else if (rc == CLI_OK) {
        if (nacre_material_uses_lightmaps(m)) {
            nacre_lightmap_fit lf = nacre_mesh_fit_lightmap(mesh, m->layer_count, CHECK_SIZE, CHECK_SIZE);
            int side = lf.side;
            printf("light maps %dx%d in a %dx%d picture (as fine as its pixels in the default view; render "
                   "--size and --lightmap-size change it)\n", side, side, CHECK_SIZE, CHECK_SIZE);
            cli_lightmap_fit_warn("check", lf);
            print_coverage();
            nacre_texel_footprint f;
            nacre_camera cam = nacre_default_view();
            print_footprint(nacre_mesh_texel_footprint(mesh, side, &cam, CHECK_SIZE, CHECK_SIZE, &f), &f);
        }
        printf("%s: ok\n", name);
    }
    nacre_mesh_destroy(mesh);
    return rc;
}

/* Every light-map object must have unique light-map UVs, as check_mesh asks of one mesh. */
static int check_scene(const char *path)
{
    nacre_error err = {0};
    nacre_scene *s = NULL;
    cli_progress_stage("loading %s (every mesh, material and texture it names)", path);
    if (nacre_scene_load(path, &s, &err) != NACRE_OK) {
        cli_material_error(&err);
        return CLI_FAIL;
    }
    cli_lightmap_fit_warn("check", nacre_scene_fit_lightmaps(s, CHECK_SIZE, CHECK_SIZE)); /* render's default sizes */
    int n = nacre_scene_summary(s, NULL, 0);
    char *buf = malloc((size_t)n + 1);
    if (buf) {
        nacre_scene_summary(s, buf, (size_t)n + 1);
        fputs(buf, stdout);
        free(buf);
    }
    int rc = CLI_OK;
    for (uint32_t i = 0; i < s->object_count && rc == CLI_OK; i++) {
        const nacre_scene_object *o = &s->objects[i];
        if (nacre_material_uses_lightmaps(o->material) && o->mesh->lightmap_uv == NACRE_LIGHTMAP_UV_NONE) {
            cli_error("check: object %u (%s) cannot have unique light maps, which its material (lighting "
                      "\"lightmap\") needs: %s", i, o->name, o->mesh->lightmap_problem);
            rc = CLI_FAIL;
        }
    }
    bool lightmaps = false;
    for (uint32_t i = 0; i < s->object_count; i++) lightmaps |= nacre_material_uses_lightmaps(s->objects[i].material);
    if (rc == CLI_OK && lightmaps) print_coverage();
    if (rc == CLI_OK) {
        nacre_texel_footprint f;
        nacre_camera cam = s->has_camera ? s->frame.camera : nacre_default_view();
        print_footprint(nacre_scene_texel_footprint(s, &cam, CHECK_SIZE, CHECK_SIZE, &f), &f);
        printf("%s: ok\n", path);
    }
    nacre_scene_destroy(s);
    return rc;
}

static int check_material(const char *path, const char *mesh_name);

int cli_check(int argc, char **argv)
{
    const char *path = NULL, *mesh_name = NULL;
    bool progress = false;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return CLI_OK;
        }
        if (!strcmp(argv[i], "--progress")) {
            progress = true;
            continue;
        }
        if (!strcmp(argv[i], "--mesh")) {
            if (i + 1 >= argc) return cli_fail(CLI_USAGE, "check: --mesh needs a mesh");
            mesh_name = argv[++i];
            continue;
        }
        if (argv[i][0] == '-' && argv[i][1]) return cli_fail(CLI_USAGE, "check: unknown option \"%s\"", argv[i]);
        if (path) return cli_fail(CLI_USAGE, "check: one material at a time (got \"%s\" and \"%s\")", path, argv[i]);
        path = argv[i];
    }
    if (!path && !mesh_name) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (path && nacre_scene_file_is_scene(path)) {
        if (mesh_name) return cli_fail(CLI_USAGE, "check: --mesh is for a material; %s is a scene", path);
        cli_progress_start("check", progress);
        int rc = check_scene(path);
        cli_progress_stop();
        return rc;
    }
    cli_progress_start("check", progress);
    int rc = check_material(path, mesh_name);
    cli_progress_stop();
    return rc;
}

/* A material alone, on a mesh, or a mesh alone. */
static int check_material(const char *path, const char *mesh_name)
{
    nacre_error err = {0};
    nacre_material *m = NULL;
    if (path) cli_progress_stage("loading %s", path);
    if (path && nacre_material_load(path, &m, &err) != NACRE_OK) {
        cli_material_error(&err);
        return CLI_FAIL;
    }
    if (m) {
        int n = nacre_material_summary(m, NULL, 0);
        char *buf = malloc((size_t)n + 1);
        if (buf) {
            nacre_material_summary(m, buf, (size_t)n + 1);
            fputs(buf, stdout);
            if (n > 0 && buf[n - 1] != '\n') fputc('\n', stdout);
            free(buf);
        }
    }
    if (m && nacre_material_uses_gltf(m))
        printf("note: %s takes maps from a glTF material (\"gltf:...\"): it works on a glTF object of a scene\n",
               path);
    int rc = mesh_name ? check_mesh(mesh_name, m) : CLI_OK;
    if (path && rc == CLI_OK) printf("%s: ok\n", path);
    nacre_material_destroy(m);
    return rc;
}
