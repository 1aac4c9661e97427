/* The comparisons of nacre bench (--shadows compare, --env compare): each material's own setting
 * at --main-size on the bench's mesh, measured as the sweep measures a point (tools/bench/
 * measure.c) under each case in turn, REPEATS rounds of all cases in one run, the median of each
 * kept (on a shared CPU a single measurement swings by 2x either way): the steady frame (fixed
 * light, moving camera) and the frame with the light (or the environment) moving. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_bench.h"

enum { REPEATS = BENCH_COMPARE_REPEATS };

static double median3(const double v[REPEATS])
{
    double a = v[0], b = v[1], c = v[2];
    return a > b ? (b > c ? b : a > c ? c : a) : (a > c ? a : b > c ? c : b);
}

FILE *cli_bench_open(const bench_config *cfg, const char *name)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", cfg->out_dir, name);
    FILE *f = fopen(path, "w");
    if (!f) cli_error("bench: cannot write %s", path);
    return f;
}

int cli_bench_compare(bench_opts *o, const char *title, const bench_case *cases, int nc, bench_point *pts,
                      char *device, size_t device_len, void (*row)(const bench_point *pts, int i, int nc))
{
    bench_config *cfg = &o->cfg;
    nacre_error err = {0};
    nacre_context *ctx = NULL;
    nacre_mesh *mesh = NULL;
    nacre_material *mats[BENCH_MAX_MATERIALS] = {0};
    nacre_image img = {0};
    int rc = CLI_FAIL, n = cfg->material_count;
    bench_view saved = cfg->view;
    for (int i = 0; i < n; ++i)
        if (nacre_material_load(cfg->materials[i], &mats[i], &err) != NACRE_OK) {
            cli_material_error(&err);
            goto done;
        }
    if ((nacre_mesh_is_builtin(cfg->mesh) ? nacre_mesh_create_builtin(cfg->mesh, &mesh, &err)
                                          : nacre_mesh_load(cfg->mesh, &mesh, &err)) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    if (nacre_context_create(&(nacre_context_desc){.device = o->device, .validate = o->validate, .log = cli_log}, &ctx,
                             &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    snprintf(device, device_len, "%s", nacre_context_device_name(ctx));
    printf("%s: %s at %dx%d on %s\n", title, cfg->mesh, cfg->main_size, cfg->main_size, device);
    for (int i = 0; i < n; ++i) {
        nacre_material *m = mats[i];
        bench_setting s = {.group = BENCH_KNOB, .material = i, .lighting = m->lighting, .taps = m->taps,
                           .lm_size = nacre_material_uses_lightmaps(m) ? m->lightmap_size : 0,
                           .size = cfg->main_size, .path = NACRE_PATH_AUTO, .base_blur = m->base_blur, .is_own = true};
        double steady[BENCH_COMPARE_MAX_CASES][REPEATS], moving[BENCH_COMPARE_MAX_CASES][REPEATS];
        for (int rep = 0; rep < REPEATS; ++rep)
            for (int c = 0; c < nc; ++c) {
                cfg->view.shadows = cases[c].shadows;
                cfg->view.env = cases[c].env;
                bench_point *p = &pts[c * BENCH_MAX_MATERIALS + i];
                snprintf(p->material, sizeof p->material, "%s", m->name ? m->name : cfg->materials[i]);
                p->set = s;
                if (bench_measure(ctx, m, mesh, &s, cfg, p, &img, &err) != NACRE_OK) {
                    cli_error("bench: %s: %s", p->material, err.message);
                    goto done;
                }
                nacre_image_free(&img);
                steady[c][rep] = p->frame_ms, moving[c][rep] = p->moving_frame_ms;
            }
        for (int c = 0; c < nc; ++c) {
            bench_point *p = &pts[c * BENCH_MAX_MATERIALS + i];
            p->frame_ms = median3(steady[c]), p->moving_frame_ms = median3(moving[c]);
        }
        row(pts, i, nc);
    }
    rc = CLI_OK;
done:
    cfg->view = saved;
    if (ctx && nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0) {
        cli_error("%u validation error(s)", nacre_context_validation_errors(ctx));
        rc = CLI_FAIL;
    }
    nacre_image_free(&img);
    for (int i = 0; i < BENCH_MAX_MATERIALS; ++i) nacre_material_destroy(mats[i]);
    nacre_mesh_destroy(mesh);
    nacre_context_destroy(ctx);
    return rc;
}
