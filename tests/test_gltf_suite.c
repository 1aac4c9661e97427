/* Every glTF 2.0 file of Debian's assimp-testmodels (Khronos sample models, the glTF Asset
 * Generator, broken files; issue 26 point 5) against tests/data/assimp_gltf2.txt: the files that
 * should render load and render in light-map mode with a constant two-layer material and with
 * materials/heart.json (textured), with no validation error; the others are refused with a message
 * naming the file and the cause, by the loader and by `nacre check --mesh` (exit 1). Every file of the folder must be listed, so that a new one is not
 * passed over. The folder: $NACRE_ASSIMP_GLTF2, else the corpus cache's copy (tools/corpus.sh
 * fetch), else the installed package's; skipped with 77 where none is there. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli_run.h"
#include "render_util.h"
#include "testlib.h"

enum { MAX_FILES = 256 };

static bool is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static const char *suite_dir(char *buf, size_t n)
{
    const char *env = getenv("NACRE_ASSIMP_GLTF2"), *cache = getenv("NACRE_CORPUS_DIR"), *home = getenv("HOME");
    if (env && *env) return snprintf(buf, n, "%s", env), buf;
    if (cache && *cache) snprintf(buf, n, "%.1500s/assimp-testmodels/usr/share/assimp/models/glTF2", cache);
    else snprintf(buf, n, "%.1500s/.cache/nacre/corpus/assimp-testmodels/usr/share/assimp/models/glTF2", home ? home : ".");
    if (is_dir(buf)) return buf;
    snprintf(buf, n, "/usr/share/assimp/models/glTF2");
    return is_dir(buf) ? buf : NULL;
}

/* The .gltf/.glb files under dir (relative to root), depth first. */
static void list_files(const char *root, const char *rel, char (*out)[512], int *n)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s%s%s", root, *rel ? "/" : "", rel);
    struct dirent **ents = NULL;
    int k = scandir(dir, &ents, NULL, alphasort);
    for (int i = 0; i < k; ++i) {
        const char *e = ents[i]->d_name;
        char sub[512], full[4608];
        snprintf(sub, sizeof sub, "%.250s%s%.250s", rel, *rel ? "/" : "", e);
        snprintf(full, sizeof full, "%s/%s", root, sub);
        size_t len = strlen(e);
        if (e[0] != '.' && is_dir(full)) list_files(root, sub, out, n);
        else if (*n < MAX_FILES && ((len > 5 && strcmp(e + len - 5, ".gltf") == 0) || (len > 4 && strcmp(e + len - 4, ".glb") == 0)))
            snprintf(out[(*n)++], 512, "%s", sub);
        free(ents[i]);
    }
    free(ents);
}

/* One light-map frame of m on mesh: rendered, finite, something covered. */
static void render_one(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, const char *what)
{
    nacre_image img;
    nacre_frame_desc f = {.camera = {.yaw_deg = 30, .pitch_deg = 20}};
    bool ok = rt_render(ctx, m, mesh, 64, 64, NACRE_PATH_FRAGMENT, &f, &img, NULL);
    CHECK_MSG(ok, "%s: the light-map render failed", what);
    if (!ok) return;
    rt_image_info info = rt_inspect(&img);
    CHECK_MSG(info.nonfinite == 0 && info.covered > 0, "%s: %zu non-finite values, %zu pixels covered", what,
              info.nonfinite, info.covered);
    nacre_image_free(&img);
}

/* s without its leading and trailing blanks (in place); NULL stays NULL. */
static char *trim(char *s)
{
    if (!s) return NULL;
    while (*s == ' ') s++;
    char *end = s + strlen(s);
    while (end > s && end[-1] == ' ') *--end = 0;
    return s;
}

static void check_file(nacre_context *ctx, const char *root, const char *rel, const char *expect, const char *text,
                       const nacre_material *constant, const nacre_material *textured)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", root, rel);
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_load(path, &mesh, &err);
    if (strcmp(expect, "refuse") == 0) {
        CHECK_MSG(r == NACRE_ERROR_MESH && !mesh, "%s: should be refused (%s), got %s", rel, text, nacre_result_name(r));
        CHECK_STR_CONTAINS(err.message, rel);
        CHECK_STR_CONTAINS(err.message, text);
        printf("refused  %s: %s\n", rel, err.message + strlen(root) + 1);
        nacre_mesh_destroy(mesh);
        /* the CLI: exit 1, the same message on stderr */
        char args[4200];
        snprintf(args, sizeof args, "check --mesh '%s'", path);
        int rc = cr_run("", args);
        CHECK_MSG(rc == 1, "nacre check --mesh %s: exit %d, want 1", rel, rc);
        const char *printed = cr_slurp("err");
        CHECK_STR_CONTAINS(printed, rel);
        CHECK_STR_CONTAINS(printed, text);
        return;
    }
    CHECK_MSG(r == NACRE_OK, "%s: %s", rel, err.message);
    if (r != NACRE_OK) return;
    const uint32_t before = nacre_context_validation_errors(ctx);
    CHECK_MSG(mesh->lightmap_uv != NACRE_LIGHTMAP_UV_NONE, "%s: no light-map UV: %s", rel, mesh->lightmap_problem);
    if (mesh->lightmap_uv != NACRE_LIGHTMAP_UV_NONE) {
        char what[600];
        snprintf(what, sizeof what, "%s with the constant material", rel);
        render_one(ctx, constant, mesh, what);
        snprintf(what, sizeof what, "%s with heart.json", rel);
        render_one(ctx, textured, mesh, what);
    }
    const uint32_t verr = nacre_context_validation_errors(ctx) - before;
    CHECK_MSG(verr == 0, "%s: %u validation errors", rel, verr);
    printf("rendered %s: %u triangles, light-map UV %s%s\n", rel, mesh->index_count / 3,
           nacre_lightmap_uv_name(mesh->lightmap_uv), mesh->uv0_generated ? ", UV0 generated" : "");
    nacre_mesh_destroy(mesh);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_gltf_suite");
    cr_init("test_gltf_suite");
    char buf[2048];
    const char *root = suite_dir(buf, sizeof buf);
    if (!root) {
        printf("assimp-testmodels not found (tools/corpus.sh fetch puts it in the corpus cache): skipping\n");
        return 77;
    }
    static char files[MAX_FILES][512];
    int n = 0;
    list_files(root, "", files, &n);
    FILE *f = fopen(nt_src("tests/data/assimp_gltf2.txt"), "r");
    CHECK(f != NULL);
    if (!f) return nt_finish("test_gltf_suite");
    nacre_context *ctx = rt_context_create();
    nacre_material *constant = nacre_material_create_default(2), *textured = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_material_load(nt_src("materials/heart.json"), &textured, &err) == NACRE_OK, "%s", err.message);
    if (constant) {
        constant->lighting = NACRE_LIGHTING_LIGHTMAP;
        constant->lightmap_size = 256;
        constant->layers[1].depth_m = 0.0005f;
    }
    if (textured) textured->lighting = NACRE_LIGHTING_LIGHTMAP, textured->lightmap_size = 256;
    static char listed[MAX_FILES][512];
    int n_listed = 0;
    char line[1024];
    while (ctx && constant && textured && fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == '\n') continue;
        line[strcspn(line, "\n")] = 0;
        char *rel = trim(strtok(line, "|")), *expect = trim(strtok(NULL, "|")), *text = trim(strtok(NULL, "|"));
        if (!rel || !expect) continue;
        if (n_listed < MAX_FILES) snprintf(listed[n_listed++], 512, "%s", rel);
        NT_CASE(rel, check_file(ctx, root, rel, expect, text ? text : "", constant, textured));
    }
    fclose(f);
    for (int i = 0; i < n; ++i) {
        bool found = false;
        for (int j = 0; j < n_listed && !found; ++j) found = strcmp(files[i], listed[j]) == 0;
        CHECK_MSG(found, "%s is in the suite but not in tests/data/assimp_gltf2.txt", files[i]);
    }
    printf("%d files in the suite, %d listed\n", n, n_listed);
    CHECK(n > 0 && n_listed == n);
    nacre_material_destroy(constant);
    nacre_material_destroy(textured);
    rt_context_finish(ctx);
    return cr_finish("test_gltf_suite", nt_finish("test_gltf_suite"));
}
