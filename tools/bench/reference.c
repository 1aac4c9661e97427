/* The reference image of a view: nacre_ref_render (nacre/ref.h) of the material with its
 * lighting set to the full light-map model, which the two optimized modes approximate, so
 * every mode is measured against the same truth. References are slow and depend only on
 * the material, mesh, size, view and the reference's own settings, so each is cached under
 * <out>/ref/ as an EXR named by a hash of all of those (the material file's bytes included).
 * A reference whose projected time (from its progress) passes the budget is cancelled, and the
 * points that need it get no error values rather than stalling the sweep. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bench.h"
#include "nacre/ref.h"

const char *bench_reference_kind(void) { return "nacre-ref"; }

static uint64_t key_of(const bench_config *cfg, const nacre_material *m, const char *name, int size, int lm)
{
    char k[512];
    snprintf(k, sizeof k, "v1|%s|%s|%s|%d|%.3f,%.3f|%.3f,%.3f|%g|%d|%d", bench_reference_kind(), NACRE_VERSION_STRING,
             name, size, cfg->view.yaw, cfg->view.pitch, cfg->view.light_yaw, cfg->view.light_pitch,
             cfg->ref_tolerance, lm, m->layer_count);
    uint64_t h = bench_fnv(BENCH_FNV_SEED, k, strlen(k));
    h = bench_fnv(h, cfg->mesh, strlen(cfg->mesh));
    if (!nacre_mesh_is_builtin(cfg->mesh)) h = bench_hash_file(h, cfg->mesh);
    /* Loaded materials: the file's bytes; generated ones are fixed by their name. */
    return m->path ? bench_hash_file(h, m->path) : h;
}

/* The budget watch: cancels once the projected total passes the budget. */
typedef struct watch {
    bench_ref_progress progress;
    void *user;
    double start, budget;
    bool over;
} watch;

static bool on_progress(void *user, double fraction)
{
    watch *w = user;
    double elapsed = bench_now_s() - w->start;
    if (w->budget > 0 && elapsed > 15 && fraction > 0.005 && elapsed / fraction > w->budget) {
        w->over = true;
        return false;
    }
    return w->progress ? w->progress(w->user, fraction) : true;
}

static int lightmap_size_for(const bench_config *cfg, const nacre_material *m)
{
    if (cfg->ref_lightmap_size >= 0) return cfg->ref_lightmap_size;
    /* Propagation work grows with layers x texels: bound it for deep stacks. */
    int lm = 8192 / (m->layer_count > 0 ? m->layer_count : 1);
    return lm > 512 ? 512 : lm < 256 ? 256 : lm;
}

nacre_result bench_reference(const bench_config *cfg, const nacre_material *m, const char *name,
                             const nacre_mesh *mesh, int size, double estimate_s, bench_ref_progress progress,
                             void *user, nacre_image *out, bench_ref_info *info, nacre_error *err)
{
    memset(out, 0, sizeof *out);
    memset(info, 0, sizeof *info);
    int lm = lightmap_size_for(cfg, m);
    info->lightmap_size = lm;
    char dir[1024], path[1200];
    snprintf(dir, sizeof dir, "%s/ref", cfg->out_dir);
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return bench_fail(err, NACRE_ERROR_IO, "%s: cannot create: %s", dir, strerror(errno));
    snprintf(path, sizeof path, "%s/%s-%d-%016llx.exr", dir, name, size,
             (unsigned long long)key_of(cfg, m, name, size, lm));
    nacre_error ignored = {0};
    if (nacre_image_read(path, out, &ignored) == NACRE_OK && out->width == size && out->height == size) {
        info->cached = true;
        return NACRE_OK;
    }
    nacre_image_free(out);
    if (cfg->ref_budget_s > 0 && estimate_s > cfg->ref_budget_s) {
        info->skipped = true;
        info->seconds = estimate_s;
        return NACRE_OK;
    }

    nacre_material *copy = malloc(sizeof *copy);
    if (!copy) return bench_fail(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    *copy = *m; /* shallow: the reference only reads it */
    copy->lighting = NACRE_LIGHTING_LIGHTMAP;
    watch w = {progress, user, bench_now_s(), cfg->ref_budget_s, false};
    nacre_ref_desc rd = {.material = copy, .mesh = mesh, .width = size, .height = size,
                         .tolerance = cfg->ref_tolerance, .lightmap_size = lm,
                         .progress = on_progress, .progress_user = &w};
    rd.frame = bench_view_frame(&cfg->view);
    nacre_result r = nacre_ref_render(&rd, out, err);
    free(copy);
    info->seconds = bench_now_s() - w.start;
    if (w.over) {
        nacre_image_free(out);
        info->skipped = true;
        return NACRE_OK;
    }
    if (r != NACRE_OK) return r;
    /* A cache that cannot be written only costs time later. */
    nacre_image_write(path, out, &ignored);
    return NACRE_OK;
}
