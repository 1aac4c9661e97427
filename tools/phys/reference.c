/* One physical reference: the scene, its cache key, a cache hit or a Blender run into the cache
 * (phys.h). Shared by nacre phys and nacre fit. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "nacre/util.h"
#include "phys.h"

const char *phys_script_path(void)
{
    const char *env = getenv("NACRE_PHYS_SCRIPT");
    if (env && *env) return env;
    if (access(NACRE_PHYS_SCRIPT_SOURCE, R_OK) == 0) return NACRE_PHYS_SCRIPT_SOURCE;
    return NACRE_PHYS_SCRIPT_INSTALLED;
}

/* Renders into the cache: the scene beside the entry, the script's image to a temporary. */
static bool render(const phys_settings *s, const phys_run *run, const char *blender, const char *script,
                   const char *dir, const char *key, const char *json, phys_result *r, nacre_error *err)
{
    char scene[4200], raw[4200], msg[512];
    snprintf(scene, sizeof scene, "%s/%s.json", dir, key);
    nacre_atomic_file a;
    if (!nacre_atomic_open(&a, scene, msg, sizeof msg)) return phys_fail(err, NACRE_ERROR_IO, "%s", msg);
    fputs(json, a.f);
    if (!nacre_atomic_commit(&a, msg, sizeof msg)) return phys_fail(err, NACRE_ERROR_IO, "%s", msg);
    if (!nacre_temp_reserve(scene, ".f32", raw, sizeof raw, msg, sizeof msg)) {
        return phys_fail(err, NACRE_ERROR_IO, "%s", msg);
    }
    int samples = 0;
    double change = 0, cycles_s = 0, start_ms = nacre_now_ms();
    bool ok = phys_blender_run(blender, script, scene, raw, run->progress, run->user, &samples, &change, &cycles_s,
                               err);
    /* The whole run, Blender's start and the scene's set-up included: what a caller waits. */
    double seconds = (nacre_now_ms() - start_ms) * 1e-3;
    ok = ok && phys_cache_store(dir, key, raw, s->width, s->height, samples, change, seconds, r, err);
    nacre_temp_discard(raw); /* left only when something failed */
    return ok;
}

bool phys_reference(const nacre_material *m, const nacre_mesh *mesh, const nacre_frame_desc *fd,
                    const phys_settings *s, const phys_run *run, phys_result *r, bool *cached, char *key_out,
                    nacre_error *err)
{
    static const phys_run none = {0};
    if (!run) run = &none;
    const char *script = phys_script_path();
    char blender[4096], dir[4096], key[17];
    memset(r, 0, sizeof *r);
    *cached = false;
    char *json = phys_scene_json(m, mesh, fd, s, err);
    bool ok = json && phys_cache_key(m, json, script, s->env_path, key, err) && phys_cache_dir(run->cache, dir, sizeof dir, err);
    if (ok && key_out) memcpy(key_out, key, sizeof key);
    if (ok) *cached = phys_cache_load(dir, key, s->width, s->height, r);
    if (ok && !*cached) {
        char kept[4400];
        snprintf(kept, sizeof kept, "the references cached in %s/ (reused by later runs); not %s, which is cached only "
                 "when Blender finishes", dir, key);
        nacre_interrupt_set_kept(kept);
        ok = phys_blender_find(run->blender, blender, sizeof blender, err) &&
             render(s, run, blender, script, dir, key, json, r, err);
    }
    free(json);
    return ok;
}

double phys_noise_ms(const phys_result *r)
{
    size_t px = (size_t)r->image.width * r->image.height, covered = 0;
    for (size_t i = 0; i < px; ++i) covered += r->image.rgba[4 * i + 3] > 0;
    return covered ? r->change * r->change * (double)px / (double)covered : 0;
}
