/* nacre bench --from DIR1 DIR2 ...: the output directories of the N shards of one sweep
 * (nacre bench --shard K/N) merged into one bench.csv in plan order, then analysed as
 * --from DIR does. Each DIR/shard.txt must name the same plan, options and device, and each
 * shard 1..N must be given once with the number of points its share of the plan has. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_bench.h"

/* The checks across manifests; false after a message. by_shard[k - 1] receives shard k's dir. */
static bool check_shards(const char *const *dirs, const bench_shard_info *info, int count, const char **by_shard)
{
    const bench_shard_info *a = &info[0];
    for (int i = 1; i < count; ++i) {
        const bench_shard_info *b = &info[i];
        if (strcmp(a->options, b->options)) {
            cli_error("bench: %s and %s are shards of different sweeps:\n  %s\n  %s", dirs[0], dirs[i], a->options,
                      b->options);
            return false;
        }
        if (a->plan != b->plan || a->count != b->count || a->total != b->total) {
            cli_error("bench: %s and %s are shards of different plans (%d and %d shards of %d and %d points; the "
                      "material or mesh files, or the device's shading path, differ)",
                      dirs[0], dirs[i], a->count, b->count, a->total, b->total);
            return false;
        }
        if (strcmp(a->device, b->device)) {
            cli_error("bench: %s ran on %s, %s on %s: timings of different devices do not merge", dirs[0], a->device,
                      dirs[i], b->device);
            return false;
        }
    }
    for (int i = 0; i < count; ++i) {
        const char **slot = &by_shard[info[i].shard - 1];
        if (*slot) {
            cli_error("bench: shard %d/%d is given twice: %s and %s", info[i].shard, a->count, *slot, dirs[i]);
            return false;
        }
        *slot = dirs[i];
    }
    for (int k = 1; k <= a->count; ++k)
        if (!by_shard[k - 1]) {
            cli_error("bench: shard %d/%d is missing (%d of the %d shards given)", k, a->count, count, a->count);
            return false;
        }
    return true;
}

/* Shard k's rows into their places in merged (k-1, k-1+N, ...); its peak into *peak. */
static bool take_shard(const char *dir, int k, const bench_shard_info *a, bench_point *merged, nacre_peak_result *peak)
{
    char path[1200], names[BENCH_MAX_MATERIALS][64];
    int name_count = 0;
    bench_point *pts = NULL;
    int rows = cli_bench_read_dir(dir, &pts, names, &name_count);
    if (rows < 0) return false;
    int want = bench_shard_size(k, a->count, a->total);
    if (rows != want) {
        cli_error("bench: %s/bench.csv has %d points; shard %d/%d of a %d-point plan has %d", dir, rows, k, a->count, a->total,
                  want);
        free(pts);
        return false;
    }
    for (int j = 0; j < rows; ++j) merged[k - 1 + j * a->count] = pts[j];
    free(pts);
    nacre_peak_result p = {0};
    snprintf(path, sizeof path, "%s/peak.csv", dir);
    if (!bench_read_peak_csv(path, &p)) {
        cli_error("bench: %s is missing or incomplete", path);
        return false;
    }
    if (!peak->size) peak->size = p.size, peak->repeats = p.repeats;
    bench_best_peak(peak, &p);
    return true;
}

/* True when a and b name the same existing directory. */
static bool same_dir(const char *a, const char *b)
{
    struct stat sa, sb;
    return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int cli_bench_merge(bench_config *cfg, const char *const *dirs, int count)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/" BENCH_SHARD_MANIFEST, dirs[0]);
    if (count == 1 && access(path, F_OK) != 0) return cli_bench_from_csv(cfg, dirs[0]);

    int rc = CLI_FAIL;
    bench_shard_info *info = calloc((size_t)count, sizeof *info);
    const char **by_shard = NULL;
    bench_point *merged = NULL;
    if (!info) goto oom;
    for (int i = 0; i < count; ++i) {
        char msg[1400];
        if (!bench_read_shard(dirs[i], &info[i], msg, sizeof msg)) {
            cli_error("bench: %s (merging needs the output directories of nacre bench --shard K/N)", msg);
            goto done;
        }
    }
    const bench_shard_info *a = &info[0];
    if (!(by_shard = calloc((size_t)a->count, sizeof *by_shard)) || !(merged = calloc((size_t)a->total, sizeof *merged)))
        goto oom;
    if (!check_shards(dirs, info, count, by_shard)) goto done;
    nacre_peak_result peak = {0};
    for (int k = 1; k <= a->count; ++k)
        if (!take_shard(by_shard[k - 1], k, a, merged, &peak)) goto done;
    /* Material indices by first appearance in plan order, as a one-process run's reader numbers them. */
    char names[BENCH_MAX_MATERIALS][64];
    int name_count = 0;
    for (int i = 0; i < a->total; ++i) {
        bench_point *p = &merged[i];
        if (p->set.group == BENCH_FAMILY) continue;
        int m = 0;
        while (m < name_count && strcmp(names[m], p->material)) ++m;
        if (m == name_count && m < BENCH_MAX_MATERIALS) snprintf(names[name_count++], 64, "%s", p->material);
        p->set.material = m < BENCH_MAX_MATERIALS ? m : 0;
    }
    if (!cli_bench_make_dir(cfg->out_dir)) goto done;
    for (int i = 0; i < count; ++i)
        if (same_dir(cfg->out_dir, dirs[i])) {
            cli_error("bench: -o %s is one of the shards: merge into another directory", cfg->out_dir);
            goto done;
        }
    bench_mark_pareto(merged, a->total);
    snprintf(path, sizeof path, "%s/bench.csv", cfg->out_dir);
    if (!bench_write_csv(path, merged, a->total)) {
        cli_error("bench: cannot write %s", path);
        goto done;
    }
    printf("%s: %d points merged from %d shards\n", path, a->total, a->count);
    snprintf(path, sizeof path, "%s/peak.csv", cfg->out_dir);
    if (!bench_write_peak_csv(path, &peak)) cli_error("bench: cannot write %s", path);
    bench_run_info run = {.device = a->device, .from_csv = true, .merged_shards = a->count};
    rc = cli_bench_analyse(cfg, cfg->out_dir, merged, a->total, name_count, &peak, &run);
    goto done;
oom:
    cli_error("bench: out of memory");
done:
    free(merged);
    free(by_shard);
    free(info);
    return rc;
}
