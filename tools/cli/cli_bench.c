/* nacre bench: error against run time over the quality settings, the layer-count sweep and
 * the device's fetch limit. The work is in tools/bench/ (the sweep itself in sweep.c); this
 * file loads what the plan needs and runs it in order: peak, the sweep, the peak again and its
 * shares. The command line is in cli_bench_opts.c, the outputs in cli_bench_report.c. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "nacre/util.h"
#include "cli_bench.h"

static char *dirname_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) : 1;
    char *d = malloc(n + 1);
    if (!d) return NULL;
    if (slash) memcpy(d, path, n);
    else d[0] = '.';
    d[n] = '\0';
    return d;
}

/* Measures the fetch limit and writes DIR/<csv>. */
static bool measure_peak(nacre_context *ctx, const bench_config *cfg, nacre_peak_result *peak, const char *csv)
{
    nacre_error err = {0};
    fprintf(stderr, "nacre: bench: measuring the peak fetch rate (%dx%d probe)\n", cfg->peak_size, cfg->peak_size);
    if (nacre_peak_measure(ctx, &(nacre_peak_desc){.size = cfg->peak_size, .repeats = cfg->peak_repeats}, peak, &err) !=
        NACRE_OK) {
        cli_error("bench: peak: %s", err.message);
        return false;
    }
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", cfg->out_dir, csv);
    if (!bench_write_peak_csv(path, peak)) cli_error("bench: cannot write %s", path);
    return true;
}

int cli_bench(int argc, char **argv)
{
    bench_opts o;
    int rc = cli_bench_parse(argc, argv, &o);
    if (rc != CLI_OK) return rc < 0 ? CLI_OK : rc;
    bench_config *cfg = &o.cfg;
    if (o.from_count) return cli_bench_merge(cfg, o.from, o.from_count);
    if (!cli_bench_make_dir(cfg->out_dir)) return CLI_FAIL;
    if (o.animate) return cli_bench_animate(&o);
    if (o.shadow_cost) return cli_bench_shadows(&o);
    if (o.env_cost) return cli_bench_env(&o);

    nacre_error err = {0};
    nacre_context *ctx = NULL;
    nacre_mesh *mesh = NULL;
    nacre_material *mats[BENCH_MAX_MATERIALS] = {0}, *family[7] = {0};
    bench_setting *plan = NULL;
    bench_point *pts = NULL;
    char *textures = NULL;
    int n = 0, failed = 0;
    rc = CLI_FAIL;

    nacre_context_desc cd = {.device = o.device, .validate = o.validate, .log = cli_log};
    if (nacre_context_create(&cd, &ctx, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    cfg->auto_path = !strcmp(nacre_context_device_type(ctx), "cpu") ? NACRE_PATH_FRAGMENT : NACRE_PATH_COMPUTE;
    const char *device = nacre_context_device_name(ctx);
    bench_run_info run = {.device = device};
    cli_bench_load_average(run.load_before, sizeof run.load_before);
    double run_start = bench_now_s();

    if (cfg->peak_only) cfg->grid = cfg->family = false, o.list = false;
    for (int i = 0; i < cfg->material_count && cfg->grid; ++i)
        if (nacre_material_load(cfg->materials[i], &mats[i], &err) != NACRE_OK) {
            cli_material_error(&err);
            if (o.materials_default && i == 0)
                cli_error("bench: run it from the source root, or name the materials with --materials");
            goto done;
        }
    if (cfg->family) {
        textures = o.textures ? strdup(o.textures) : NULL;
        if (!textures) {
            char *d = dirname_of(cfg->materials[0]);
            size_t len = d ? strlen(d) + 10 : 0;
            textures = d ? malloc(len) : NULL;
            if (textures) snprintf(textures, len, "%s/textures", d);
            free(d);
        }
        static const int L[7] = {1, 2, 4, 8, 16, 32, 64};
        for (int i = 0; i < 7; ++i)
            if (!textures || !(family[i] = bench_family_create(L[i], textures))) {
                cli_error("bench: out of memory");
                goto done;
            }
    }
    nacre_result mr = nacre_mesh_is_builtin(cfg->mesh) ? nacre_mesh_create_builtin(cfg->mesh, &mesh, &err)
                                                       : nacre_mesh_load(cfg->mesh, &mesh, &err);
    if (mr != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    n = cfg->peak_only ? 0 : bench_plan(cfg, mats, &plan);
    if (cfg->peak_only) {
        nacre_peak_result peak;
        if (measure_peak(ctx, cfg, &peak, "peak.csv")) {
            bench_print_peak(stdout, &peak);
            rc = CLI_OK;
        }
        goto done;
    }
    bench_shard_info shard = {.shard = cfg->shard, .count = cfg->shard_count, .total = n};
    if (cfg->shard_count && n > 0) {
        if (n < cfg->shard_count) {
            cli_error("bench: --shard %d/%d: the plan has only %d points, so at most %d shards", cfg->shard,
                      cfg->shard_count, n, n);
            goto done;
        }
        shard.plan = bench_plan_id(cfg, plan, n, mats);
        snprintf(shard.device, sizeof shard.device, "%s", device);
        bench_options_string(cfg, shard.options, sizeof shard.options);
        n = bench_shard_select(plan, n, cfg->shard, cfg->shard_count);
    }
    if (n <= 0 || !(pts = calloc((size_t)n, sizeof *pts))) {
        cli_error("bench: nothing to measure (or out of memory)");
        goto done;
    }
    if (o.list) {
        for (int i = 0; i < n; ++i) {
            const bench_setting *s = &plan[i];
            char label[128];
            bench_setting_label(s, s->material >= 0 ? mats[s->material]->name : "family", label, sizeof label);
            /* Numbered as in the whole plan, also for a shard. */
            int number = cfg->shard_count ? cfg->shard + i * cfg->shard_count : i + 1;
            printf("%4d %-6s %s%s%s", number, s->group == BENCH_GRID ? "grid" : s->group == BENCH_KNOB ? "knob" : "family",
                   label, s->is_own ? " (own)" : "", s->is_highest ? " (highest)" : "");
            if (s->family_layers) printf(" layers=%d", s->family_layers);
            printf("\n");
        }
        rc = CLI_OK;
        goto done;
    }
    /* Before anything is measured: a physical scene for every material, and Blender. */
    if (cfg->phys && !bench_phys_check(cfg, mats, mesh, &err)) {
        cli_error("bench: --phys: %s", err.message);
        goto done;
    }
    nacre_peak_result peak;
    if (!measure_peak(ctx, cfg, &peak, "peak-before.csv")) goto done;
    bench_print_peak(stderr, &peak);

    if (!bench_sweep(ctx, cfg, plan, n, mats, family, mesh, device, shard.total, pts, &run, &failed)) goto done;
    /* The peak again, after the sweep: the machine's load may have changed. */
    nacre_peak_result peak_after;
    if (!cfg->quick && measure_peak(ctx, cfg, &peak_after, "peak-after.csv")) {
        bench_print_peak(stderr, &peak_after);
        run.peak_before = peak, run.peak_after = peak_after, run.have_after = true;
        bench_best_peak(&peak, &peak_after);
    }
    bench_apply_peak(pts, n, &peak);
    if (cfg->shard_count) rc = cli_bench_report_shard(cfg, &peak, pts, n, &shard, failed);
    else rc = cli_bench_report(cfg, &peak, pts, n, &run, failed, run_start);
done:
    if (ctx && nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0) {
        cli_error("%u validation error(s)", nacre_context_validation_errors(ctx));
        rc = CLI_FAIL;
    }
    free(pts);
    free(plan);
    free(textures);
    for (int i = 0; i < 7; ++i) nacre_material_destroy(family[i]);
    for (int i = 0; i < BENCH_MAX_MATERIALS; ++i) nacre_material_destroy(mats[i]);
    nacre_mesh_destroy(mesh);
    nacre_context_destroy(ctx);
    return rc;
}
