/* Light maps on meshes whose UV0 cannot hold them as it is (mirrored halves, stacked islands,
 * tiled UVs, a separate TEXCOORD_1; tests/data/lm_*.gltf from tools/gen_fixture.c) and on every
 * glTF under $NACRE_SHARED_ASSETS/gltf (with --assets; skipped where that folder is absent): on a two-layer material of constant colours, light-map
 * mode and normal-taps compute the same light up to the light-map blur, so the two images must
 * agree within PSNR_MIN over several views (the built-in sphere, whose UV0 is unique, gives about
 * 80 dB; a light map shared by two parts of a mesh gives 15-30 dB). Both shading paths are run in
 * light-map mode. A mesh whose UV0 island overlaps itself (lm_folded, the duck's case) gets charts of
 * its geometry and passes too.
 * Parallax offsets reach the light maps through each island's 2x2: a textured, deep material on a
 * sphere renders the same through an atlas as through UV0.
 *
 * With --corpus (test_lightmap_uv_corpus): every model of the real-asset corpus
 * (tests/data/corpus.txt, fetched by tools/corpus.sh into $NACRE_CORPUS_DIR, else
 * ~/.cache/nacre/corpus; skipped with 77 where it is absent) and the shared assets, in four views
 * (yaw 0, 90, 180, 270 at pitch 15) on the fragment path, with zero validation errors; per model it
 * prints the worst dB, the light-map size in use, the light-map UV and the time, and writes the
 * table of docs/corpus.md to $NACRE_BINARY_DIR/test-scratch/corpus.md (tools/corpus.sh table).
 *
 * Side-by-side pictures (light-map | normal-taps | x10 difference, one row per view) go to
 * $NACRE_BINARY_DIR/test-scratch/lightmap_uv_<mesh>.png. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mesh_uv.h"
#include "nacre/scene.h"
#include "nacre/util.h"
#include "render_util.h"
#include "testlib.h"

#define PSNR_MIN 40.0
#define PARALLAX_PSNR_MIN 55.0
#define SIZE 128

static const float VIEWS[][2] = {{30, 20}, {150, 15}, {-110, -25}, {-20, 60}};
enum { VIEW_COUNT = sizeof VIEWS / sizeof VIEWS[0] };
static const float CORPUS_VIEWS[4][2] = {{0, 15}, {90, 15}, {180, 15}, {270, 15}};

/* The light-map size of the constant material: 512, or smaller for the sub-texel fixture. */
static int g_lightmap_size = 512;

/* Two constant layers: a half-opaque skin over an opaque red one 0.5 mm below. */
static nacre_material *constant_material(nacre_lighting lighting)
{
    nacre_material *m = nacre_material_create_default(2);
    if (!m) return NULL;
    m->lighting = lighting;
    m->lightmap_size = g_lightmap_size;
    const float base0[3] = {0.8f, 0.6f, 0.5f}, base1[3] = {0.7f, 0.15f, 0.1f};
    memcpy(m->layers[0].base_color, base0, sizeof base0);
    memcpy(m->layers[1].base_color, base1, sizeof base1);
    m->layers[0].opacity = 0.6f;
    m->layers[1].opacity = 1.0f;
    m->layers[1].depth_m = 0.0005f;
    return m;
}

/* Copies img into row `row`, column `col` of the sheet (SIZE x SIZE cells). */
static void blit(nacre_image *sheet, const nacre_image *img, int col, int row, float scale, const nacre_image *minus)
{
    for (int y = 0; y < SIZE; ++y)
        for (int x = 0; x < SIZE; ++x) {
            const float *s = img->rgba + 4 * ((size_t)y * SIZE + x);
            float *d = sheet->rgba + 4 * ((size_t)(row * SIZE + y) * sheet->width + (size_t)(col * SIZE + x));
            for (int c = 0; c < 3; ++c) {
                float v = s[c];
                if (minus) v = fabsf(v - minus->rgba[4 * ((size_t)y * SIZE + x) + c]);
                d[c] = v * scale;
            }
            d[3] = 1;
        }
}

/* The file name without its folder and last extension, cut to n - 1 bytes. */
static void basename_no_ext(const char *path, char *out, size_t n)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t len = strlen(b);
    if (len > n - 1) len = n - 1;
    memcpy(out, b, len);
    out[len] = 0;
    char *dot = strrchr(out, '.');
    if (dot) *dot = 0;
}

/* One view of a kept renderer (the light maps, which do not depend on the view, are computed
 * when it is made), or a new one; false with the reason printed. */
static bool render_view(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, nacre_shading_path path,
                        const nacre_frame_desc *f, nacre_renderer **keep, nacre_image *out)
{
    if (!*keep) return rt_render(ctx, m, mesh, SIZE, SIZE, path, f, out, keep);
    nacre_error err = {0};
    nacre_result r = nacre_renderer_render(*keep, f, &err);
    if (r == NACRE_OK) r = nacre_renderer_read_image(*keep, out, &err);
    if (r != NACRE_OK) fprintf(stderr, "render failed: %s: %s\n", nacre_result_name(r), err.message);
    return r == NACRE_OK;
}

/* What compare_modes measured on one mesh. */
typedef struct modes_result {
    double worst_db;
    int lightmap_size;  /* in use, from the light-map renderer's stats; 0 if none ran */
    double lightmap_s;  /* wall seconds of the light-map renderer: made (light maps included) and every view */
} modes_result;

/* Light-map mode (on `paths` shading paths: fragment, then compute) against normal-taps over
 * `views`; one renderer per mode and path serves every view. */
static modes_result compare_modes(nacre_context *ctx, const nacre_mesh *mesh, const char *label, const float (*views)[2],
                                  int view_count, int paths)
{
    nacre_material *lm = constant_material(NACRE_LIGHTING_LIGHTMAP);
    nacre_material *nt = constant_material(NACRE_LIGHTING_NORMAL_TAPS);
    nacre_image sheet = {3 * SIZE, view_count * SIZE, calloc((size_t)3 * SIZE * view_count * SIZE * 4, sizeof(float))};
    modes_result res = {.worst_db = INFINITY};
    size_t total = 0;
    nacre_renderer *want_r = NULL, *got_r[2] = {NULL, NULL};
    static const nacre_shading_path path_of[2] = {NACRE_PATH_FRAGMENT, NACRE_PATH_COMPUTE};
    for (int v = 0; v < view_count && lm && nt; ++v) {
        nacre_frame_desc f = {.camera = {.yaw_deg = views[v][0], .pitch_deg = views[v][1]}};
        nacre_image want, got[2] = {{0}, {0}};
        if (!render_view(ctx, nt, mesh, NACRE_PATH_FRAGMENT, &f, &want_r, &want)) {
            CHECK_MSG(false, "%s: normal-taps render failed", label);
            break;
        }
        for (int p = 0; p < paths; ++p) {
            double t0 = nt_now_s();
            bool ok = render_view(ctx, lm, mesh, path_of[p], &f, &got_r[p], &got[p]);
            if (p == 0) res.lightmap_s += nt_now_s() - t0;
            if (!ok) {
                CHECK_MSG(false, "%s: light-map render failed", label);
                got[p] = (nacre_image){0};
                continue;
            }
            size_t covered;
            double db = rt_psnr(&got[p], &want, &covered);
            printf("  %-12s view yaw %4.0f pitch %3.0f, %s path: %6.1f dB over %zu pixels\n", label, views[v][0],
                   views[v][1], p ? "compute" : "fragment", db, covered);
            /* a one-sided sheet (lm_folded) may show no front face in a view */
            total += covered;
            if (covered > 0 && db < res.worst_db) res.worst_db = db;
        }
        if (sheet.rgba && got[0].rgba) {
            blit(&sheet, &got[0], 0, v, 1, NULL);
            blit(&sheet, &want, 1, v, 1, NULL);
            blit(&sheet, &got[0], 2, v, 10, &want);
        }
        nacre_image_free(&want);
        nacre_image_free(&got[0]);
        nacre_image_free(&got[1]);
    }
    CHECK_MSG(total > (size_t)1000 * (size_t)view_count, "%s: only %zu pixels covered over %d views", label, total,
              view_count);
    if (got_r[0]) {
        const nacre_stats *st = nacre_renderer_stats(got_r[0]);
        res.lightmap_size = st && st->object_count ? st->objects[0].lightmap_size : lm->lightmap_size;
    }
    if (!got_r[0]) res.worst_db = 0;
    if (sheet.rgba) {
        char name[256], file[320], path[2048];
        basename_no_ext(label, name, sizeof name);
        snprintf(file, sizeof file, "lightmap_uv_%s.png", name);
        nacre_image_write(rt_scratch(path, sizeof path, file), &sheet, NULL);
    }
    free(sheet.rgba);
    nacre_renderer_destroy(want_r);
    nacre_renderer_destroy(got_r[0]);
    nacre_renderer_destroy(got_r[1]);
    nacre_material_destroy(lm);
    nacre_material_destroy(nt);
    return res;
}

static void check_mesh(nacre_context *ctx, const char *path_or_builtin)
{
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_is_builtin(path_or_builtin) ? nacre_mesh_create_builtin(path_or_builtin, &mesh, &err)
                                                            : nacre_mesh_load(path_or_builtin, &mesh, &err);
    CHECK_MSG(r == NACRE_OK, "%s: %s", path_or_builtin, err.message);
    if (r != NACRE_OK) return;
    char label[256];
    basename_no_ext(path_or_builtin, label, sizeof label);
    double worst = compare_modes(ctx, mesh, label, VIEWS, VIEW_COUNT, 2).worst_db;
    printf("%s: worst %.1f dB (need >= %.0f)\n", label, worst, PSNR_MIN);
    CHECK_MSG(worst >= PSNR_MIN, "%s: light-map mode differs from normal-taps: %.1f dB < %.0f dB", label, worst,
              PSNR_MIN);
    nacre_mesh_destroy(mesh);
}

/* The 3 m asset (tests/data/scenes/big_asset.json: lm_mirrored's atlas scaled 15 times) at the
 * light-map size the per-picture budget gives it for the check's own picture size, so that what
 * is checked is what a user's first picture gets. */
static void check_big_asset(nacre_context *ctx)
{
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_load(nt_src("tests/data/scenes/big_asset.json"), &s, &err) == NACRE_OK, "%s", err.message);
    if (!s) return;
    nacre_scene_fit_lightmaps(s, SIZE, SIZE);
    const nacre_scene_object *o = &s->objects[0];
    CHECK(s->object_count == 1 && o->texel_budget);
    g_lightmap_size = o->material->lightmap_size;
    double worst = compare_modes(ctx, o->mesh, "big_asset", VIEWS, VIEW_COUNT, 2).worst_db;
    printf("big_asset (%d^2 light maps from the budget): worst %.1f dB (need >= %.0f)\n", g_lightmap_size, worst,
           PSNR_MIN);
    CHECK_MSG(worst >= PSNR_MIN, "3 m asset: light-map mode differs from normal-taps: %.1f dB < %.0f dB", worst,
              PSNR_MIN);
    g_lightmap_size = 512;
    nacre_scene_destroy(s);
}

/* Parallax through the atlas: heart.json (normal maps, 3 mm deep) on a sphere whose UV0 covers a
 * quarter of the unit square, against the same sphere with UV0 moved by one tile, where the
 * layer maps read the same texels but the light maps go through an atlas at about four times the
 * scale. The parallax offsets must be carried through the 2x2 to match. */
static nacre_mesh *quarter_sphere(float shift)
{
    nacre_mesh *m = NULL;
    if (nacre_mesh_create_builtin("sphere", &m, NULL) != NACRE_OK) return NULL;
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        nacre_vertex *v = &m->vertices[i];
        for (int k = 0; k < 2; ++k) v->uv[k] = 0.25f * v->uv[k] + (k == 0 ? shift : 0.0f), v->uv_density[k] *= 4.0f;
    }
    m->uv_density_mean[0] *= 4.0f, m->uv_density_mean[1] *= 4.0f;
    if (nacre_mesh_lightmap_setup(m, NULL, NULL) != NACRE_OK) nacre_mesh_destroy(m), m = NULL;
    return m;
}

static void check_parallax(nacre_context *ctx)
{
    nacre_material *mat = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_material_load(nt_src("materials/heart.json"), &mat, &err) == NACRE_OK, "%s", err.message);
    nacre_mesh *plain = quarter_sphere(0), *atlas = quarter_sphere(1);
    if (!mat || !plain || !atlas) return;
    CHECK(plain->lightmap_uv == NACRE_LIGHTMAP_UV_UV0 && atlas->lightmap_uv == NACRE_LIGHTMAP_UV_ATLAS);
    mat->lightmap_size = 2048;
    mat->layers[1].depth_m = 0.01f; /* deep, for a long parallax offset */
    /* A clear gap: 10 mm of the myocardium's medium would glow the fibres away (docs/physics.md 9). */
    for (int c = 0; c < 3; ++c) mat->layers[1].sigma_s[c] = mat->layers[1].sigma_a[c] = 0;
    nacre_frame_desc f = {.camera = {.yaw_deg = 20, .pitch_deg = 10}};
    nacre_image want, got;
    if (rt_render(ctx, mat, plain, 192, 192, NACRE_PATH_FRAGMENT, &f, &want, NULL)) {
        for (int p = 0; p < 2; ++p) {
            if (!rt_render(ctx, mat, atlas, 192, 192, p ? NACRE_PATH_COMPUTE : NACRE_PATH_FRAGMENT, &f, &got, NULL)) {
                CHECK(false);
                continue;
            }
            size_t covered;
            double db = rt_psnr(&got, &want, &covered);
            printf("parallax through the atlas (scale %.2f), %s path: %.1f dB\n",
                   atlas->vertices[atlas->indices[0]].lm_from_uv[0], p ? "compute" : "fragment", db);
            /* 61 dB measured on lavapipe; the light-map lookups without the 2x2 give 47 dB */
            CHECK_MSG(db >= PARALLAX_PSNR_MIN, "heart.json on the atlas differs from UV0: %.1f dB < %.0f dB", db,
                      PARALLAX_PSNR_MIN);
            nacre_image_free(&got);
        }
        nacre_image_free(&want);
    }
    nacre_material_destroy(mat);
    nacre_mesh_destroy(plain);
    nacre_mesh_destroy(atlas);
}

/* One corpus model: loaded, compared in CORPUS_VIEWS, one row of the table; `label` names its
 * sheet, `maker` its row. */
static void corpus_model(nacre_context *ctx, const char *path, const char *label, const char *maker, FILE *table)
{
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    double t0 = nt_now_s();
    nacre_result r = nacre_mesh_load(path, &mesh, &err);
    const double load_s = nt_now_s() - t0;
    CHECK_MSG(r == NACRE_OK, "%s: %s", label, err.message);
    if (r != NACRE_OK) {
        fprintf(table, "| %s | %s | - | not loaded | - | - | %.2f | - | %s |\n", label, maker, load_s, err.message);
        return;
    }
    const uint32_t before = nacre_context_validation_errors(ctx);
    modes_result res = {0};
    bool refused = mesh->lightmap_uv == NACRE_LIGHTMAP_UV_NONE;
    if (!refused) res = compare_modes(ctx, mesh, label, CORPUS_VIEWS, 4, 1);
    const uint32_t verr = nacre_context_validation_errors(ctx) - before;
    const bool pass = !refused && res.worst_db >= PSNR_MIN && verr == 0;
    printf("%s: worst %.1f dB, light map %d texels (%s), light-map mode %.2f s, load %.2f s, %u validation errors%s\n",
           label, res.worst_db, res.lightmap_size, nacre_lightmap_uv_name(mesh->lightmap_uv), res.lightmap_s, load_s,
           verr, refused ? " (refused in light-map mode)" : "");
    CHECK_MSG(!refused, "%s: refused in light-map mode: %s", label, mesh->lightmap_problem);
    CHECK_MSG(refused || res.worst_db >= PSNR_MIN, "%s: light-map mode differs from normal-taps: %.1f dB < %.0f dB",
              label, res.worst_db, PSNR_MIN);
    CHECK_MSG(verr == 0, "%s: %u validation errors", label, verr);
    fprintf(table, "| %s | %s | %u | %s | %d | %.1f | %.2f | %u | %s |\n", label, maker, mesh->index_count / 3,
            nacre_lightmap_uv_name(mesh->lightmap_uv), res.lightmap_size, res.worst_db, load_s + res.lightmap_s, verr,
            pass ? "pass" : refused ? "refused" : "below 40 dB");
    nacre_mesh_destroy(mesh);
}

static bool has_suffix(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* Every .gltf/.glb under dir, depth first, in name order: checked, or with a table, corpus rows. */
static int check_assets(nacre_context *ctx, const char *dir, int depth, FILE *table)
{
    struct dirent **list = NULL;
    int n = scandir(dir, &list, NULL, alphasort), found = 0;
    for (int i = 0; i < n; ++i) {
        const char *e = list[i]->d_name;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e);
        struct stat st;
        if (e[0] != '.' && stat(path, &st) == 0) {
            if (S_ISDIR(st.st_mode) && depth < 4) found += check_assets(ctx, path, depth + 1, table);
            else if (S_ISREG(st.st_mode) && (has_suffix(e, ".gltf") || has_suffix(e, ".glb"))) {
                char label[256];
                basename_no_ext(path, label, sizeof label);
                if (table) corpus_model(ctx, path, label, "shared assets", table);
                else check_mesh(ctx, path);
                found++;
            }
        }
        free(list[i]);
    }
    free(list);
    return found;
}

/* Field k (0-based) of a manifest line "a | b | c", trimmed, into out. */
static void manifest_field(const char *line, int k, char *out, size_t n)
{
    const char *p = line;
    for (int i = 0; i < k && p; ++i) p = strchr(p, '|'), p = p ? p + 1 : NULL;
    out[0] = 0;
    if (!p) return;
    while (*p == ' ') p++;
    size_t len = strcspn(p, "|\n");
    while (len && p[len - 1] == ' ') len--;
    snprintf(out, n, "%.*s", (int)(len < n ? len : n - 1), p);
}

/* The manifest's models in the cache: path, label (profile folder + file stem), maker; the count,
 * or -1 where one is missing (the cache is absent or incomplete). */
enum { CORPUS_MAX = 128 };
typedef struct corpus_entry {
    char path[4096], label[256], maker[128];
} corpus_entry;

static int corpus_models(corpus_entry *out, int max)
{
    FILE *f = fopen(nt_src("tests/data/corpus.txt"), "r");
    CHECK_MSG(f != NULL, "tests/data/corpus.txt cannot be read");
    if (!f) return -1;
    const char *env = getenv("NACRE_CORPUS_DIR"), *home = getenv("HOME");
    char cache[1024], line[8192];
    if (env && *env) snprintf(cache, sizeof cache, "%s", env);
    else snprintf(cache, sizeof cache, "%s/.cache/nacre/corpus", home ? home : ".");
    int n = 0, missing = 0;
    while (fgets(line, sizeof line, f) && n < max) {
        if (strncmp(line, "model", 5) != 0) continue;
        char pkg[256], rel[2048], dir[256];
        manifest_field(line, 1, pkg, sizeof pkg);
        manifest_field(line, 2, rel, sizeof rel);
        manifest_field(line, 3, out[n].maker, sizeof out[n].maker);
        /* as tools/corpus.sh names the package's folder: @scope/name -> scope+name */
        snprintf(dir, sizeof dir, "%s", pkg[0] == '@' ? pkg + 1 : pkg);
        for (char *c = dir; *c; ++c)
            if (*c == '/') *c = '+';
        snprintf(out[n].path, sizeof out[n].path, "%.1000s/%.200s/%.2000s", cache, dir, rel);
        char stem[128], parent[128];
        basename_no_ext(rel, stem, sizeof stem);
        char *slash = strrchr(rel, '/');
        if (slash) *slash = 0;
        basename_no_ext(rel, parent, sizeof parent);
        snprintf(out[n].label, sizeof out[n].label, "%s-%s", parent, stem);
        struct stat st;
        if (stat(out[n].path, &st) != 0) {
            if (!missing++) printf("corpus model not in the cache: %s\n", out[n].path);
        }
        n++;
    }
    fclose(f);
    return missing ? -1 : n;
}

static int run_corpus(void)
{
    static corpus_entry models[CORPUS_MAX];
    int n = corpus_models(models, CORPUS_MAX);
    if (n < 0) {
        printf("the corpus is not in the cache: run tools/corpus.sh fetch; skipping\n");
        return 77;
    }
    nacre_atomic_file table;
    char path[2048], err[512];
    CHECK_MSG(nacre_atomic_open(&table, rt_scratch(path, sizeof path, "corpus.md"), err, sizeof err), "%s", err);
    nacre_context *ctx = rt_context_create();
    fprintf(table.f, "Measured by `test_lightmap_uv_corpus` on %s: a constant two-layer material, light-map mode "
                     "against normal-taps at %dx%d in four views (yaw 0, 90, 180, 270 at pitch 15), fragment path; "
                     "time: loading the file, the light maps and the four light-map frames.\n\n",
            ctx ? nacre_context_device_name(ctx) : "?", SIZE, SIZE);
    fprintf(table.f, "| model | maker | triangles | light-map UV | light-map size | worst dB | time s | validation "
                     "errors | result |\n|---|---|---|---|---|---|---|---|---|\n");
    /* one case a model, so that `-p LABEL` runs one (the table then holds what ran) */
    NT_CASE("corpus size", CHECK_MSG(n >= 30, "%d corpus models, issue 21 asks at least 30", n));
    for (int i = 0; i < n; ++i)
        NT_CASE(models[i].label, corpus_model(ctx, models[i].path, models[i].label, models[i].maker, table.f));
    const char *root = getenv("NACRE_SHARED_ASSETS");
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/gltf", root ? root : "../shared/assets");
    struct stat st;
    if (stat(dir, &st) == 0 && S_ISDIR(st.st_mode)) NT_CASE("shared assets", check_assets(ctx, dir, 0, table.f));
    else printf("shared assets not found (%s): the corpus runs without them\n", dir);
    CHECK_MSG(nacre_atomic_commit(&table, err, sizeof err), "%s", err);
    printf("table: %s\n", path);
    rt_context_finish(ctx);
    return nt_finish("test_lightmap_uv_corpus");
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_lightmap_uv");
    if (argc > 1 && strcmp(argv[1], "--corpus") == 0) return run_corpus();
    if (argc > 1 && strcmp(argv[1], "--assets") == 0) {
        const char *root = getenv("NACRE_SHARED_ASSETS");
        char dir[4096];
        snprintf(dir, sizeof dir, "%s/gltf", root ? root : "../shared/assets");
        struct stat st;
        if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
            printf("shared assets not found (%s): skipping\n", dir);
            return 77;
        }
        nacre_context *ctx = rt_context_create();
        NT_CASE("assets", {
            int n = check_assets(ctx, dir, 0, NULL);
            printf("%d shared glTF assets checked\n", n);
            CHECK(n > 0);
        });
        rt_context_finish(ctx);
        return nt_finish("test_lightmap_uv_assets");
    }
    nacre_context *ctx = rt_context_create();
    NT_CASE("sphere", check_mesh(ctx, "sphere"));
    /* one fixture per failure class of real assets (tools/fixture/gen_fixture.c) */
    static const char *const fixtures[] = {"mirrored", "stacked", "tiled", "uv1", "folded",
                                           "slivers", "zero_area", "subtexel", "uv1_some"};
    for (size_t i = 0; i < sizeof fixtures / sizeof fixtures[0]; ++i) {
        char rel[64];
        snprintf(rel, sizeof rel, "tests/data/lm_%s.gltf", fixtures[i]);
        g_lightmap_size = strcmp(fixtures[i], "subtexel") == 0 ? 64 : 512;
        NT_CASE(fixtures[i], check_mesh(ctx, nt_src(rel)));
    }
    g_lightmap_size = 512;
    NT_CASE("3 m asset", check_big_asset(ctx));
    NT_RUN_WITH(check_parallax, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_lightmap_uv");
}
