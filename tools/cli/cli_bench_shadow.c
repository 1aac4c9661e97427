/* nacre bench --shadows compare: what the shadow maps cost. Each material's own setting at
 * --main-size on the bench's mesh, measured as the sweep measures a point (tools/bench/measure.c)
 * in one run with the light's shadows off and on, alternately, REPEATS times each (the median of
 * each kept: on a shared CPU a single pair swings by 2x either way): the steady frame (fixed
 * light, moving camera: the maps are rendered once) and the frame with the light moving (maps
 * and light maps every frame). DIR/shadows.csv and DIR/shadows.md, with the ratios against the
 * 1.5x target. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_bench.h"

enum { REPEATS = 3 };

static double median3(const double v[REPEATS])
{
    double a = v[0], b = v[1], c = v[2];
    return a > b ? (b > c ? b : a > c ? c : a) : (a > c ? a : b > c ? c : b);
}

static bool write_outputs(const bench_config *cfg, const bench_point *off, const bench_point *on, int n,
                          const char *device)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/shadows.csv", cfg->out_dir);
    FILE *f = fopen(path, "w");
    if (!f) return cli_error("bench: cannot write %s", path), false;
    fprintf(f, "material,size,frames,steady_off_ms,steady_on_ms,steady_ratio,moving_off_ms,moving_on_ms,moving_ratio\n");
    for (int i = 0; i < n; ++i)
        fprintf(f, "%s,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", off[i].material, off[i].set.size, off[i].frames,
                off[i].frame_ms, on[i].frame_ms, on[i].frame_ms / off[i].frame_ms, off[i].moving_frame_ms,
                on[i].moving_frame_ms, on[i].moving_frame_ms / off[i].moving_frame_ms);
    bool ok = fclose(f) == 0;
    snprintf(path, sizeof path, "%s/shadows.md", cfg->out_dir);
    if (!(f = fopen(path, "w"))) return cli_error("bench: cannot write %s", path), false;
    fprintf(f, "# Shadows' cost: %s on %s\n\nGPU ms per frame (medians of %d timed frames and of %d with the light moving; "
               "the median of %d such measurements, off and on alternately, in one run) at %dx%d, each material's own "
               "setting. Target: within 1.5x.\n\n"
               "| material | steady off | steady on | ratio | light moving off | light moving on | ratio | target |\n"
               "|---|---:|---:|---:|---:|---:|---:|---|\n",
            cfg->mesh, device, cfg->frames, cfg->moving_frames, REPEATS, cfg->main_size, cfg->main_size);
    for (int i = 0; i < n; ++i) {
        double rs = on[i].frame_ms / off[i].frame_ms, rm = on[i].moving_frame_ms / off[i].moving_frame_ms;
        bool moving = off[i].moving_frames > 0;
        fprintf(f, "| %s | %.2f | %.2f | %.2fx | ", off[i].material, off[i].frame_ms, on[i].frame_ms, rs);
        if (moving) fprintf(f, "%.2f | %.2f | %.2fx | ", off[i].moving_frame_ms, on[i].moving_frame_ms, rm);
        else fprintf(f, "- | - | - | ");
        fprintf(f, "%s |\n", rs <= 1.5 && (!moving || rm <= 1.5) ? "met" : "missed");
    }
    return fclose(f) == 0 && ok;
}

int cli_bench_shadows(bench_opts *o)
{
    bench_config *cfg = &o->cfg;
    nacre_error err = {0};
    nacre_context *ctx = NULL;
    nacre_mesh *mesh = NULL;
    nacre_material *mats[BENCH_MAX_MATERIALS] = {0};
    bench_point *pts = calloc(2 * BENCH_MAX_MATERIALS, sizeof *pts);
    nacre_image img = {0};
    int rc = CLI_FAIL, n = cfg->material_count;
    if (!pts) return cli_fail(CLI_FAIL, "bench: out of memory");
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
    const char *device = nacre_context_device_name(ctx);
    printf("shadows' cost: %s at %dx%d on %s\n%-10s %10s %10s %7s %11s %11s %7s\n", cfg->mesh, cfg->main_size,
           cfg->main_size, device, "material", "steady off", "steady on", "ratio", "moving off", "moving on", "ratio");
    bench_point *off = pts, *on = pts + BENCH_MAX_MATERIALS;
    for (int i = 0; i < n; ++i) {
        nacre_material *m = mats[i];
        bench_setting s = {.group = BENCH_KNOB, .material = i, .lighting = m->lighting, .taps = m->taps,
                           .lm_size = nacre_material_uses_lightmaps(m) ? m->lightmap_size : 0,
                           .size = cfg->main_size, .path = NACRE_PATH_AUTO, .base_blur = m->base_blur, .is_own = true};
        double steady[2][REPEATS], moving[2][REPEATS];
        for (int rep = 0; rep < REPEATS; ++rep)
            for (int pass = 0; pass < 2; ++pass) {
                cfg->view.shadows = pass ? NACRE_SHADOWS_ON : NACRE_SHADOWS_OFF;
                bench_point *p = pass ? &on[i] : &off[i];
                snprintf(p->material, sizeof p->material, "%s", m->name ? m->name : cfg->materials[i]);
                p->set = s;
                if (bench_measure(ctx, m, mesh, &s, cfg, p, &img, &err) != NACRE_OK) {
                    cli_error("bench: %s: %s", p->material, err.message);
                    goto done;
                }
                nacre_image_free(&img);
                steady[pass][rep] = p->frame_ms, moving[pass][rep] = p->moving_frame_ms;
            }
        off[i].frame_ms = median3(steady[0]), on[i].frame_ms = median3(steady[1]);
        off[i].moving_frame_ms = median3(moving[0]), on[i].moving_frame_ms = median3(moving[1]);
        printf("%-10s %10.2f %10.2f %6.2fx %11.2f %11.2f %6.2fx\n", off[i].material, off[i].frame_ms, on[i].frame_ms,
               on[i].frame_ms / off[i].frame_ms, off[i].moving_frame_ms, on[i].moving_frame_ms,
               on[i].moving_frame_ms / off[i].moving_frame_ms);
    }
    if (!write_outputs(cfg, off, on, n, device)) goto done;
    printf("wrote %s/shadows.csv, shadows.md\n", cfg->out_dir);
    rc = CLI_OK;
done:
    if (ctx && nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0) {
        cli_error("%u validation error(s)", nacre_context_validation_errors(ctx));
        rc = CLI_FAIL;
    }
    nacre_image_free(&img);
    for (int i = 0; i < BENCH_MAX_MATERIALS; ++i) nacre_material_destroy(mats[i]);
    nacre_mesh_destroy(mesh);
    nacre_context_destroy(ctx);
    free(pts);
    return rc;
}
