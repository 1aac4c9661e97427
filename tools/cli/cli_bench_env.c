/* nacre bench --env compare: what the environment light and the shadows cost together (issue 22
 * point 6). Each material's own setting at --main-size on the bench's mesh (cli_bench_compare.c)
 * without either (today's light: no environment, no shadow maps) and with both (--env-map's
 * HDRI, the light's shadows on): the steady frame, the frame with the light moving, and, with
 * both, the frame with the environment turning 7 degrees (its SH terms projected again on the
 * CPU from the prefiltered level 0 before the frame, outside the GPU times, as the viewer's
 * slider does). DIR/env.csv (two rows a material, with the env-* and shadow-* target bytes: the
 * leave-out) and DIR/env.md, the ratios against the 1.5x targets: steady with against without,
 * each change with both against today's light change. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_bench.h"

enum { WITHOUT, WITH, TURNING, CASES };

static bool moves(const bench_point *p) { return p->moving_frames > 0; }

static bool write_outputs(const bench_config *cfg, const bench_point *pts, int n, const char *env, const char *device)
{
    FILE *f = cli_bench_open(cfg, "env.csv");
    if (!f) return false;
    fprintf(f, "material,size,frames,moving_frames,case,env_bytes,shadow_bytes,steady_ms,light_change_ms,env_change_ms,"
               "steady_ratio,light_change_ratio,env_change_ratio\n");
    for (int i = 0; i < n; ++i) {
        const bench_point *o = &pts[WITHOUT * BENCH_MAX_MATERIALS + i], *w = &pts[WITH * BENCH_MAX_MATERIALS + i],
                          *t = &pts[TURNING * BENCH_MAX_MATERIALS + i];
        for (int c = WITHOUT; c <= WITH; ++c) {
            const bench_point *p = c == WITH ? w : o;
            fprintf(f, "%s,%d,%d,%d,%s,%llu,%llu,%.4f,", p->material, p->set.size, p->frames, p->moving_frames,
                    c == WITH ? "env+shadows" : "without", (unsigned long long)p->env_bytes,
                    (unsigned long long)p->shadow_bytes, p->frame_ms);
            if (moves(p)) fprintf(f, "%.4f,", p->moving_frame_ms);
            else fprintf(f, ",");
            if (c == WITH && moves(p)) fprintf(f, "%.4f,", t->moving_frame_ms);
            else fprintf(f, ",");
            if (c == WITHOUT) fprintf(f, ",,\n");
            else if (moves(p))
                fprintf(f, "%.4f,%.4f,%.4f\n", w->frame_ms / o->frame_ms, w->moving_frame_ms / o->moving_frame_ms,
                        t->moving_frame_ms / o->moving_frame_ms);
            else fprintf(f, "%.4f,,\n", w->frame_ms / o->frame_ms);
        }
    }
    bool ok = fclose(f) == 0;
    if (!(f = cli_bench_open(cfg, "env.md"))) return false;
    fprintf(f, "# The environment's and shadows' cost: %s on %s\n\nGPU ms per frame (medians of %d timed frames and of "
               "%d with the light or the environment moving; the median of %d such measurements, the cases in turn, "
               "in one run) at %dx%d, each material's own setting. Without: no environment, no shadow maps (today's "
               "light). With: %s and the light's shadows. Targets: steady within 1.5x, a change within 1.5x of "
               "today's light change.\n\n"
               "| material | steady without | steady with | ratio | light change without | light change with | "
               "ratio | env change with | ratio | targets |\n"
               "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n",
            cfg->mesh, device, cfg->frames, cfg->moving_frames, BENCH_COMPARE_REPEATS, cfg->main_size, cfg->main_size, env);
    for (int i = 0; i < n; ++i) {
        const bench_point *o = &pts[WITHOUT * BENCH_MAX_MATERIALS + i], *w = &pts[WITH * BENCH_MAX_MATERIALS + i],
                          *t = &pts[TURNING * BENCH_MAX_MATERIALS + i];
        double rs = w->frame_ms / o->frame_ms, rl = w->moving_frame_ms / o->moving_frame_ms,
               re = t->moving_frame_ms / o->moving_frame_ms;
        fprintf(f, "| %s | %.2f | %.2f | %.2fx | ", o->material, o->frame_ms, w->frame_ms, rs);
        if (moves(o)) fprintf(f, "%.2f | %.2f | %.2fx | %.2f | %.2fx | ", o->moving_frame_ms, w->moving_frame_ms, rl,
                              t->moving_frame_ms, re);
        else fprintf(f, "- | - | - | - | - | ");
        fprintf(f, "%s |\n", rs <= 1.5 && (!moves(o) || (rl <= 1.5 && re <= 1.5)) ? "met" : "missed");
    }
    return fclose(f) == 0 && ok;
}

static void print_row(const bench_point *pts, int i, int nc)
{
    (void)nc;
    const bench_point *o = &pts[WITHOUT * BENCH_MAX_MATERIALS + i], *w = &pts[WITH * BENCH_MAX_MATERIALS + i],
                      *t = &pts[TURNING * BENCH_MAX_MATERIALS + i];
    if (i == 0)
        printf("%-10s %9s %9s %6s %10s %10s %6s %10s %6s %9s %9s\n", "material", "steady", "+env+shd", "ratio",
               "light chg", "+env+shd", "ratio", "env chg", "ratio", "env B", "shadow B");
    printf("%-10s %9.2f %9.2f %5.2fx ", o->material, o->frame_ms, w->frame_ms, w->frame_ms / o->frame_ms);
    if (moves(o))
        printf("%10.2f %10.2f %5.2fx %10.2f %5.2fx", o->moving_frame_ms, w->moving_frame_ms,
               w->moving_frame_ms / o->moving_frame_ms, t->moving_frame_ms, t->moving_frame_ms / o->moving_frame_ms);
    else printf("%10s %10s %6s %10s %6s", "-", "-", "-", "-", "-");
    printf(" %9llu %9llu (without: %llu, %llu)\n", (unsigned long long)w->env_bytes, (unsigned long long)w->shadow_bytes,
           (unsigned long long)o->env_bytes, (unsigned long long)o->shadow_bytes);
}

int cli_bench_env(bench_opts *o)
{
    nacre_image img = {0};
    nacre_env_specular spec = {0};
    nacre_error err = {0};
    if (nacre_image_read(o->env.path, &img, &err) != NACRE_OK || nacre_env_specular_make(&img, &spec, &err) != NACRE_OK) {
        nacre_image_free(&img);
        return cli_fail(CLI_FAIL, "bench: --env-map %s: %s", o->env.path, err.message);
    }
    nacre_image_free(&img);
    bench_point *pts = calloc(CASES * BENCH_MAX_MATERIALS, sizeof *pts);
    if (!pts) {
        nacre_env_specular_free(&spec);
        return cli_fail(CLI_FAIL, "bench: out of memory");
    }
    const bench_env env = {.specular = &spec, .intensity = o->env.intensity, .rotation_deg = o->env.rotation},
                    turning = {.specular = &spec, .intensity = o->env.intensity, .rotation_deg = o->env.rotation, .turn = true};
    const bench_case cases[CASES] = {[WITHOUT] = {.shadows = NACRE_SHADOWS_OFF},
                                     [WITH] = {.shadows = NACRE_SHADOWS_ON, .env = &env},
                                     [TURNING] = {.shadows = NACRE_SHADOWS_ON, .env = &turning}};
    char device[256];
    printf("environment: %s (intensity %g, rotation %g)\n", o->env.path, o->env.intensity, o->env.rotation);
    int rc = cli_bench_compare(o, "environment's and shadows' cost", cases, CASES, pts, device, sizeof device, print_row);
    if (rc == CLI_OK && !write_outputs(&o->cfg, pts, o->cfg.material_count, o->env.path, device)) rc = CLI_FAIL;
    if (rc == CLI_OK) printf("wrote %s/env.csv, env.md\n", o->cfg.out_dir);
    free(pts);
    nacre_env_specular_free(&spec);
    return rc;
}
