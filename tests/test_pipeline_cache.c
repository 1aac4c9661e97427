/* The pipeline cache on disk (nacre_context_desc.pipeline_cache_dir, engine/gpu/pipeline_cache.c):
 * a first context writes the file at destroy, a second one is seeded from it and makes the same
 * picture bit for bit; a corrupt, truncated or foreign file is ignored with a warning on the log
 * (no crash, the same picture) and rewritten. Prints the contexts' create + first-frame times. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/util.h"
#include "render_util.h"
#include "testlib.h"

static char g_warning[1024];
static unsigned g_warnings;

static void on_log(void *user, nacre_log_level level, const char *msg)
{
    (void)user;
    /* Only the cache's own (validation's performance warnings come this way too). */
    if (level == NACRE_LOG_WARNING && !strncmp(msg, "pipeline cache", 14)) snprintf(g_warning, sizeof g_warning, "%s", msg), g_warnings++;
}

static char g_dir[1024], g_file[2048];

/* The one cache file in g_dir (its path in g_file), or false. */
static bool find_file(void)
{
    DIR *d = opendir(g_dir);
    if (!d) return false;
    bool found = false;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        if (!strncmp(e->d_name, "pipelines-", 10) && strstr(e->d_name, ".bin") && !strstr(e->d_name, ".tmp")) {
            snprintf(g_file, sizeof g_file, "%s/%s", g_dir, e->d_name);
            found = true;
        }
    closedir(d);
    return found;
}

/* A context on g_dir, one frame of the heart read back; the bytes it loaded in *loaded. */
static bool run(nacre_image *out, size_t *loaded, double *ms)
{
    g_warning[0] = '\0', g_warnings = 0;
    double t0 = nacre_now_ms();
    nacre_context *ctx = NULL;
    nacre_error err = {0};
    const char *v = getenv("NACRE_VALIDATE");
    nacre_context_desc cd = {.validate = v && *v == '1', .log = on_log, .pipeline_cache_dir = g_dir};
    nacre_result r = nacre_context_create(&cd, &ctx, &err);
    if (r == NACRE_ERROR_NO_DEVICE) {
        printf("SKIP: no Vulkan device: %s\n", err.message);
        exit(77);
    }
    CHECK_MSG(r == NACRE_OK, "context: %s", err.message);
    if (r != NACRE_OK) return false;
    *loaded = nacre_context_pipeline_cache_loaded(ctx);
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    bool ok = rt_load("materials/heart.json", "heart", &m, &mesh) &&
              rt_render(ctx, m, mesh, 64, 48, NACRE_PATH_AUTO, NULL, out, NULL);
    *ms = nacre_now_ms() - t0;
    CHECK(ok);
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
    CHECK_MSG(nacre_context_validation_errors(ctx) == 0, "%u validation errors", nacre_context_validation_errors(ctx));
    nacre_context_destroy(ctx);
    return ok;
}

static bool write_bytes(const char *path, const void *b, size_t n)
{
    FILE *f = fopen(path, "wb");
    bool ok = f && fwrite(b, 1, n, f) == n;
    if (f) ok = fclose(f) == 0 && ok;
    return ok;
}

static size_t read_bytes(const char *path, unsigned char *b, size_t cap)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    size_t n = fread(b, 1, cap, f);
    fclose(f);
    return n;
}

/* A damaged file: ignored with a warning naming `why`, the same picture, the file rewritten so
 * that the next context loads it again. */
static void check_ignored(const char *label, const char *why, const nacre_image *want)
{
    nacre_image img = {0};
    size_t loaded = 1;
    double ms = 0;
    if (!run(&img, &loaded, &ms)) return;
    CHECK_MSG(loaded == 0, "%s: %zu bytes loaded from a damaged file", label, loaded);
    CHECK_MSG(g_warnings >= 1, "%s: no warning", label);
    CHECK_STR_CONTAINS(g_warning, why);
    CHECK_STR_CONTAINS(g_warning, "ignored");
    CHECK_MSG(rt_max_diff(&img, want) == 0, "%s: the picture differs by %g", label, rt_max_diff(&img, want));
    nacre_image_free(&img);
    printf("%s: ignored with \"%s\"\n", label, g_warning);
    nacre_image again = {0};
    if (run(&again, &loaded, &ms)) CHECK_MSG(loaded > 0 && g_warnings == 0, "%s: the rewritten file loads (%zu bytes)", label, loaded);
    nacre_image_free(&again);
}

static void test_cache_file(void)
{
    rt_scratch(g_dir, sizeof g_dir, "pipeline_cache");
    if (find_file()) remove(g_file);
    nacre_image cold = {0}, warm = {0};
    size_t loaded = 1;
    double cold_ms = 0, warm_ms = 0;
    if (!run(&cold, &loaded, &cold_ms)) return;
    CHECK_MSG(loaded == 0 && g_warnings == 0, "a missing file: nothing loaded (%zu), no warning (%s)", loaded, g_warning);
    CHECK_MSG(find_file(), "the cache file is written at destroy in %s", g_dir);
    if (run(&warm, &loaded, &warm_ms)) {
        CHECK_MSG(loaded > 0 && g_warnings == 0, "the warm context loads the file (%zu bytes; %s)", loaded, g_warning);
        CHECK_MSG(rt_max_diff(&warm, &cold) == 0, "the warm cache's picture differs by %g", rt_max_diff(&warm, &cold));
    }
    printf("context + first frame: cold %.0f ms, warm %.0f ms (%zu bytes of cache)\n", cold_ms, warm_ms, loaded);

    static unsigned char b[64u << 20];
    size_t n = read_bytes(g_file, b, sizeof b);
    CHECK(n > 40);
    if (n > 40) {
        b[n - 1] ^= 0x5a; /* a flipped byte in the driver's data */
        CHECK(write_bytes(g_file, b, n));
        check_ignored("flipped byte", "corrupt", &cold);
        n = read_bytes(g_file, b, sizeof b);
        CHECK(write_bytes(g_file, b, n / 2));
        check_ignored("truncated", "truncated", &cold);
        CHECK(write_bytes(g_file, "garbage", 7));
        check_ignored("garbage", "not a nacre pipeline cache", &cold);
    }
    nacre_image_free(&cold);
    nacre_image_free(&warm);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_pipeline_cache");
    NT_RUN(test_cache_file);
    return nt_finish("test_pipeline_cache");
}
