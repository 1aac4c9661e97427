/* nacre bench --phys: the physical reference of the bench's view (tools/phys: Blender's Cycles
 * on the scene a material stands for, docs/physics.md), one per grid material and size, at the
 * bench's own view, light and size, cached under <out>/phys by tools/phys's key of every input.
 * The bench then has two truths: nacre ref (its own model, converged) and this one. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

#ifdef NACRE_HAVE_PHYS
#include "phys/phys.h"

static phys_settings settings_of(const bench_config *cfg, int size)
{
    phys_settings s = {.width = size, .height = size, .max_samples = cfg->phys_max_samples,
                       .tolerance = cfg->phys_tolerance};
    /* nacre phys's first round; fewer when the cap is lower. */
    s.start_samples = cfg->phys_max_samples < 16 ? cfg->phys_max_samples : 16;
    s.medium = cfg->phys_medium;
    /* The bench's images are one sample per pixel, so its reference samples the pixel centre. */
    s.filter = PHYS_FILTER_POINT;
    return s;
}

bool bench_phys_check(const bench_config *cfg, nacre_material *const *materials, const nacre_mesh *mesh,
                      nacre_error *err)
{
    nacre_frame_desc fd = bench_view_frame(&cfg->view);
    phys_settings s = settings_of(cfg, cfg->sizes[0]);
    for (int i = 0; i < cfg->material_count; ++i) {
        char *json = phys_scene_json(materials[i], mesh, &fd, &s, err);
        if (!json) return false;
        free(json);
    }
    char blender[4096];
    return phys_blender_find(cfg->blender, blender, sizeof blender, err);
}

nacre_result bench_phys_reference(const bench_config *cfg, const nacre_material *m, const nacre_mesh *mesh, int size,
                                  bench_phys_progress progress, void *user, nacre_image *out, bench_phys_info *info,
                                  nacre_error *err)
{
    memset(out, 0, sizeof *out);
    memset(info, 0, sizeof *info);
    char dir[1200];
    snprintf(dir, sizeof dir, "%s/phys", cfg->out_dir);
    nacre_frame_desc fd = bench_view_frame(&cfg->view);
    phys_settings s = settings_of(cfg, size);
    phys_run run = {.cache = dir, .blender = cfg->blender, .progress = progress, .user = user};
    phys_result r;
    if (!phys_reference(m, mesh, &fd, &s, &run, &r, &info->cached, NULL, err))
        return err && err->code != NACRE_OK ? err->code : NACRE_ERROR_IO;
    *out = r.image;
    info->samples = r.samples, info->change = r.change, info->seconds = r.seconds;
    return NACRE_OK;
}
#else
bool bench_phys_check(const bench_config *cfg, nacre_material *const *materials, const nacre_mesh *mesh,
                      nacre_error *err)
{
    (void)cfg, (void)materials, (void)mesh;
    bench_fail(err, NACRE_ERROR_UNSUPPORTED, "this nacre was built without nacre phys (tools/phys)");
    return false;
}

nacre_result bench_phys_reference(const bench_config *cfg, const nacre_material *m, const nacre_mesh *mesh, int size,
                                  bench_phys_progress progress, void *user, nacre_image *out, bench_phys_info *info,
                                  nacre_error *err)
{
    (void)cfg, (void)m, (void)mesh, (void)size, (void)progress, (void)user, (void)info;
    memset(out, 0, sizeof *out);
    return bench_fail(err, NACRE_ERROR_UNSUPPORTED, "this nacre was built without nacre phys (tools/phys)");
}
#endif
