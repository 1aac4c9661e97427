/* nacre bench --animate FILE: the animated case (tools/bench/anim.c) for the materials (default
 * materials/heart.json) and the generated family's 1, 2, 4 and 8 layers, on FILE's first clip;
 * DIR/anim.csv (one row each), DIR/anim_frames.csv (the GPU ms of every posed frame by clip
 * time, a column each) and its plot, DIR/anim.md (the table, and the target: a moving frame
 * within 3x a still frame with one light change). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_bench.h"

enum { ANIM_ROWS = BENCH_MAX_MATERIALS + 4 };

static bool write_outputs(const char *dir, const bench_anim_row *rows, int n, const char *mesh, const char *device)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/anim.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f) return cli_error("bench: cannot write %s", path), false;
    fprintf(f, "material,layers,size,frames,still_ms,light_ms,moving_ms,pose_cpu_ms,moving_over_light,moving_cpu_ms,"
               "skin_ms,palette_cpu_ms\n");
    for (int i = 0; i < n; ++i)
        fprintf(f, "%s,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", rows[i].material, rows[i].layers, rows[i].size,
                rows[i].frames, rows[i].still_ms, rows[i].light_ms, rows[i].moving_ms, rows[i].pose_ms,
                rows[i].moving_ms / rows[i].light_ms, rows[i].moving_cpu_ms, rows[i].skin_ms, rows[i].gpu_pose_ms);
    bool ok = fclose(f) == 0;
    snprintf(path, sizeof path, "%s/anim_frames.csv", dir);
    if (!(f = fopen(path, "w"))) return cli_error("bench: cannot write %s", path), false;
    fprintf(f, "t_s");
    for (int i = 0; i < n; ++i) fprintf(f, ",%s_%d", rows[i].material, rows[i].layers);
    fprintf(f, "\n");
    for (int k = 0; k < rows[0].frames; ++k) {
        fprintf(f, "%.4f", rows[0].t[k]);
        for (int i = 0; i < n; ++i) fprintf(f, ",%.4f", rows[i].frame_ms[k]);
        fprintf(f, "\n");
    }
    ok = fclose(f) == 0 && ok;
    snprintf(path, sizeof path, "%s/anim.md", dir);
    if (!(f = fopen(path, "w"))) return cli_error("bench: cannot write %s", path), false;
    fprintf(f, "# The animated case: %s on %s\n\nGPU ms per frame (medians over %d frames each) at %dx%d: held still (light "
               "maps reused), the light moving every frame (light maps recomputed), the mesh posed every frame (light maps "
               "follow) by the GPU's skin pass (its own GPU ms beside) and by the CPU with an upload; the CPU ms of a "
               "frame's pose: the GPU path's palette, the CPU path's sampling, rebuilding and upload.\n\n"
               "| material | layers | still | light moving | mesh moving (GPU pose) | skin pass | moving / light moving "
               "| mesh moving (CPU pose) | palette CPU ms | CPU pose ms | target |\n"
               "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n",
            mesh, device, rows[0].frames, rows[0].size, rows[0].size);
    for (int i = 0; i < n; ++i) {
        const double ratio = rows[i].moving_ms / rows[i].light_ms;
        fprintf(f, "| %s | %d | %.2f | %.2f | %.2f | %.3f | %.2fx | %.2f | %.3f | %.3f | %s |\n", rows[i].material,
                rows[i].layers, rows[i].still_ms, rows[i].light_ms, rows[i].moving_ms, rows[i].skin_ms, ratio,
                rows[i].moving_cpu_ms, rows[i].gpu_pose_ms, rows[i].pose_ms, ratio <= 3.0 ? "met (within 3x)" : "missed");
    }
    return (fclose(f) == 0) && ok;
}

int cli_bench_animate(bench_opts *o)
{
    bench_config *cfg = &o->cfg;
    nacre_error err = {0};
    nacre_context *ctx = NULL;
    nacre_mesh *mesh = NULL;
    nacre_anim *anim = NULL;
    nacre_material *mats[ANIM_ROWS] = {0};
    bench_anim_row *rows = calloc(ANIM_ROWS, sizeof *rows);
    uint32_t clip = 0;
    int n = 0, rc = CLI_FAIL;
    const char *heart = "materials/heart.json";
    const int count = o->materials_default ? 1 : cfg->material_count;
    if (!rows) return cli_fail(CLI_FAIL, "bench: out of memory");
    for (int i = 0; i < count; ++i)
        if (nacre_material_load(o->materials_default ? heart : cfg->materials[i], &mats[n++], &err) != NACRE_OK) {
            cli_material_error(&err);
            goto done;
        }
    char textures[1100];
    const char *first = o->materials_default ? heart : cfg->materials[0], *slash = strrchr(first, '/');
    snprintf(textures, sizeof textures, "%s", o->textures ? o->textures : "");
    if (!o->textures) snprintf(textures, sizeof textures, "%.*s/textures", slash ? (int)(slash - first) : 1, slash ? first : ".");
    static const int L[4] = {1, 2, 4, 8};
    for (int i = 0; i < 4; ++i)
        if (!(mats[n++] = bench_family_create(L[i], textures))) {
            cli_error("bench: out of memory");
            goto done;
        }
    if (nacre_mesh_load(o->animate, &mesh, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    if ((rc = cli_open_clip("bench", o->animate, NULL, mesh, &anim, &clip)) != CLI_OK) goto done;
    rc = CLI_FAIL;
    if (nacre_context_create(&(nacre_context_desc){.device = o->device, .validate = o->validate, .log = cli_log}, &ctx,
                             &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    /* --frames' default of 10 is for the sweep's medians: the clip gets 24 frames unless told */
    const int frames = o->frames_given ? cfg->frames : 24;
    printf("animated case: %s clip %u (%s), %d frames each at %dx%d on %s\n", o->animate, clip,
           nacre_anim_clip_name(anim, clip), frames, cfg->main_size, cfg->main_size, nacre_context_device_name(ctx));
    printf("%-10s %6s %9s %12s %11s %8s %8s %10s %10s %9s\n", "material", "layers", "still ms", "light mov ms",
           "moving ms", "skin ms", "ratio", "cpu mov ms", "palette ms", "pose ms");
    for (int i = 0; i < n; ++i) {
        if (bench_animated(ctx, mats[i], mesh, anim, clip, cfg->main_size, frames, &rows[i], &err) != NACRE_OK) {
            cli_error("bench: %s: %s", rows[i].material, err.message);
            goto done;
        }
        printf("%-10s %6d %9.2f %12.2f %11.2f %8.3f %7.2fx %10.2f %10.3f %9.3f\n", rows[i].material, rows[i].layers,
               rows[i].still_ms, rows[i].light_ms, rows[i].moving_ms, rows[i].skin_ms, rows[i].moving_ms / rows[i].light_ms,
               rows[i].moving_cpu_ms, rows[i].gpu_pose_ms, rows[i].pose_ms);
    }
    if (!write_outputs(cfg->out_dir, rows, n, o->animate, nacre_context_device_name(ctx))) goto done;
    char msg[256];
    if (cfg->plots) {
        bench_plot_anim(cfg->out_dir, rows, n, msg, sizeof msg);
        printf("%s\n", msg);
    }
    printf("wrote %s/anim.csv, anim_frames.csv, anim.md\n", cfg->out_dir);
    rc = CLI_OK;
done:
    if (ctx && nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0) {
        cli_error("%u validation error(s)", nacre_context_validation_errors(ctx));
        rc = CLI_FAIL;
    }
    for (int i = 0; i < ANIM_ROWS; ++i) nacre_material_destroy(mats[i]);
    nacre_anim_destroy(anim);
    nacre_mesh_destroy(mesh);
    nacre_context_destroy(ctx);
    free(rows);
    return rc;
}
