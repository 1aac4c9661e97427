/* nacre bench: the outputs of a sweep (CSV files, summary, plots) or of one shard of it, and
 * --from DIR, which redoes the summary and plots from an earlier run's CSV files; the output
 * directory made (cli_bench_make_dir, also used by cli_bench_merge.c). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "nacre/util.h"
#include "cli_bench.h"

bool cli_bench_make_dir(const char *d)
{
    if (mkdir(d, 0777) == 0 || errno == EEXIST) return true;
    cli_error("bench: cannot create %s: %s", d, strerror(errno));
    return false;
}

void cli_bench_load_average(char *buf, size_t len)
{
    snprintf(buf, len, "unknown");
    FILE *f = fopen("/proc/loadavg", "r");
    if (!f) return;
    if (fgets(buf, (int)len, f)) {
        /* "1.23 0.98 0.75 2/345 6789": keep the three averages. */
        char *p = buf;
        for (int spaces = 0; *p; ++p)
            if (*p == ' ' && ++spaces == 3) break;
        *p = '\0';
    }
    fclose(f);
}

int cli_bench_report(const bench_config *cfg, const nacre_peak_result *peak, bench_point *pts, int n,
                     bench_run_info *run, int failed, double run_start)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/peak.csv", cfg->out_dir);
    if (!bench_write_peak_csv(path, peak)) cli_error("bench: cannot write %s", path);
    bench_mark_pareto(pts, n);

    snprintf(path, sizeof path, "%s/bench.csv", cfg->out_dir);
    if (!bench_write_csv(path, pts, n)) {
        return cli_fail(CLI_FAIL, "bench: cannot write %s", path);
    }
    printf("%s: %d points (%d failed)\n", path, n, failed);
    snprintf(path, sizeof path, "%s/summary.md", cfg->out_dir);
    nacre_atomic_file a;
    char msg[1400];
    if (!nacre_atomic_open(&a, path, msg, sizeof msg)) return cli_fail(CLI_FAIL, "bench: %s", msg);
    run->wall_s = bench_now_s() - run_start;
    cli_bench_load_average(run->load_after, sizeof run->load_after);
    bench_write_summary(a.f, cfg, peak, pts, n, run);
    if (!nacre_atomic_commit(&a, msg, sizeof msg)) return cli_fail(CLI_FAIL, "bench: %s", msg);
    printf("%s: peaks, fronts, recommended default, layer sweep, targets\n", path);
    if (cfg->plots) {
        char msg[256];
        bench_plots(cfg->out_dir, cfg, pts, n, msg, sizeof msg);
        printf("%s/: %s\n", cfg->out_dir, msg);
    }
    return failed ? CLI_FAIL : CLI_OK;
}

int cli_bench_read_dir(const char *dir, bench_point **pts, char names[][64], int *name_count)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/bench.csv", dir);
    int n = bench_read_csv(path, pts, names, name_count);
    if (n < 0) cli_error("bench: %s is missing or not a bench.csv of this version", path);
    return n;
}

int cli_bench_from_csv(bench_config *cfg, const char *dir)
{
    char path[1200], names[BENCH_MAX_MATERIALS][64];
    int count = 0;
    bench_point *pts = NULL;
    int n = cli_bench_read_dir(dir, &pts, names, &count);
    if (n < 0) return CLI_FAIL;
    bench_run_info run = {.device = "(see bench.csv)", .from_csv = true};
    nacre_peak_result peak = {0};
    snprintf(path, sizeof path, "%s/peak.csv", dir);
    bool have_peak = bench_read_peak_csv(path, &peak);
    snprintf(path, sizeof path, "%s/peak-before.csv", dir);
    bool before = bench_read_peak_csv(path, &run.peak_before);
    snprintf(path, sizeof path, "%s/peak-after.csv", dir);
    run.have_after = before && bench_read_peak_csv(path, &run.peak_after);
    if (!have_peak) cli_error("bench: no %s/peak.csv: the peak table will be empty", dir);
    int rc = cli_bench_analyse(cfg, dir, pts, n, count, &peak, &run);
    free(pts);
    return rc;
}

int cli_bench_analyse(bench_config *cfg, const char *dir, bench_point *pts, int n, int material_count,
                      const nacre_peak_result *peak, bench_run_info *run)
{
    char path[1200];
    /* The sweep's shape from its rows: sizes, the main size (most grid points), groups. */
    cfg->out_dir = dir;
    cfg->material_count = material_count;
    cfg->size_count = 0;
    cfg->grid = cfg->family = false;
    int grid_at[BENCH_MAX_SIZES] = {0};
    /* The automatic path is the grid's: compute if any grid row ran there (a GPU), else fragment. */
    cfg->auto_path = NACRE_PATH_FRAGMENT;
    for (int i = 0; i < n; ++i) {
        const bench_setting *st = &pts[i].set;
        cfg->grid |= st->group != BENCH_FAMILY, cfg->family |= st->group == BENCH_FAMILY;
        if (st->path == NACRE_PATH_COMPUTE && st->group == BENCH_GRID) cfg->auto_path = NACRE_PATH_COMPUTE;
        int k;
        for (k = 0; k < cfg->size_count; ++k)
            if (cfg->sizes[k] == st->size) break;
        if (k == cfg->size_count && k < BENCH_MAX_SIZES) cfg->sizes[cfg->size_count++] = st->size;
        if (k < BENCH_MAX_SIZES && st->group == BENCH_GRID) grid_at[k]++;
    }
    int best = 0;
    for (int k = 1; k < cfg->size_count; ++k)
        if (grid_at[k] > grid_at[best]) best = k;
    cfg->main_size = cfg->sizes[best];
    for (int i = 0; i < n; ++i) cfg->frames = pts[i].frames > cfg->frames ? pts[i].frames : cfg->frames;
    bench_mark_pareto(pts, n);
    snprintf(path, sizeof path, "%s/summary.md", dir);
    nacre_atomic_file a;
    char msg[1400];
    if (!nacre_atomic_open(&a, path, msg, sizeof msg)) return cli_fail(CLI_FAIL, "bench: %s", msg);
    bench_write_summary(a.f, cfg, peak, pts, n, run);
    if (!nacre_atomic_commit(&a, msg, sizeof msg)) return cli_fail(CLI_FAIL, "bench: %s", msg);
    if (run->merged_shards) printf("%s: from %d points merged from %d shards\n", path, n, run->merged_shards);
    else printf("%s: from %d points of %s/bench.csv\n", path, n, dir);
    if (cfg->plots) {
        char msg[256];
        bench_plots(dir, cfg, pts, n, msg, sizeof msg);
        printf("%s/: %s\n", dir, msg);
    }
    return CLI_OK;
}

int cli_bench_report_shard(const bench_config *cfg, const nacre_peak_result *peak, bench_point *pts, int n,
                           const bench_shard_info *shard, int failed)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/peak.csv", cfg->out_dir);
    if (!bench_write_peak_csv(path, peak)) cli_error("bench: cannot write %s", path);
    /* The marks need every point: the merge sets them; a shard's column says 0. */
    for (int i = 0; i < n; ++i) pts[i].pareto = false;
    snprintf(path, sizeof path, "%s/bench.csv", cfg->out_dir);
    if (!bench_write_csv(path, pts, n)) return cli_fail(CLI_FAIL, "bench: cannot write %s", path);
    printf("%s: %d points (%d failed), shard %d/%d\n", path, n, failed, shard->shard, shard->count);
    if (!bench_write_shard(cfg->out_dir, shard))
        return cli_fail(CLI_FAIL, "bench: cannot write %s/" BENCH_SHARD_MANIFEST, cfg->out_dir);
    snprintf(path, sizeof path, "%s/summary.md", cfg->out_dir);
    nacre_atomic_file a;
    char msg[1400];
    if (!nacre_atomic_open(&a, path, msg, sizeof msg)) return cli_fail(CLI_FAIL, "bench: %s", msg);
    fprintf(a.f, "# nacre bench summary: shard %d/%d\n\nDevice: %s. This shard measured %d of the plan's %d points "
               "(%d failed). The fronts, the recommended default, the layer sweep and the targets need every point: "
               "merge the output directories of all %d shards with `nacre bench --from DIR1 DIR2 ... -o OUT`.\n",
            shard->shard, shard->count, shard->device, n, shard->total, failed, shard->count);
    if (!nacre_atomic_commit(&a, msg, sizeof msg)) return cli_fail(CLI_FAIL, "bench: %s", msg);
    printf("%s: shard %d/%d; merge all %d shards with nacre bench --from DIR1 DIR2 ... -o OUT\n", path, shard->shard,
           shard->count, shard->count);
    return failed ? CLI_FAIL : CLI_OK;
}
