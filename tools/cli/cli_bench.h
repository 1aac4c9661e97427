/* Internal to nacre bench: the parts of tools/cli/cli_bench.c's command, one job each.
 * cli_bench_opts.c parses the command line, cli_bench.c runs the sweep (tools/bench/sweep.c),
 * cli_bench_report.c writes what a sweep (or --from DIR) gives. */
#ifndef NACRE_CLI_BENCH_H
#define NACRE_CLI_BENCH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "bench/bench.h"
#include "cli.h"

/* --env compare's HDRI without --env-map: Debian's blender-data installs it. */
#define BENCH_ENV_DEFAULT "/usr/share/blender/datafiles/studiolights/world/courtyard.exr"

#define CLI_BENCH_MAX_FROM 256

typedef struct bench_opts {
    bench_config cfg;
    const char *device, *textures;
    const char *animate; /* --animate FILE: the animated case alone (cli_bench_anim.c) */
    bool shadow_cost;    /* --shadows compare: shadows' cost alone (cli_bench_shadow.c) */
    bool env_cost;       /* --env compare: the environment's and shadows' cost alone (cli_bench_env.c) */
    cli_env env;         /* --env-map FILE, --env-intensity X, --env-rotation DEG: its environment */
    const char *from[CLI_BENCH_MAX_FROM]; /* --from DIR...: one earlier run, or the shards to merge */
    int from_count;
    bool out_given;
    bool validate, sizes_given, frames_given, list;
    bool env_given;  /* --env-map, --env-intensity or --env-rotation: they need --env compare */
    bool phys_given; /* a --phys-* option or --blender: they need --phys */
    bool materials_default; /* no --materials: the sample materials, run from the source root */
    char materials_buf[4096];
} bench_opts;

/* Fills o from argv (argv[0] is "bench"): CLI_OK, CLI_USAGE after a message, or -1 when
 * --help printed the usage. */
int cli_bench_parse(int argc, char **argv, bench_opts *o);

/* --animate FILE (cli_bench_anim.c): the animated case into DIR (anim.csv, anim_frames.csv and
 * its plot, anim.md). CLI_OK or CLI_FAIL after a message. */
int cli_bench_animate(bench_opts *o);

/* --shadows compare (cli_bench_shadow.c): each material's own setting at --main-size with the
 * light's shadows off and on, a steady frame and a light change each; DIR/shadows.csv and
 * DIR/shadows.md (the ratios against the 1.5x target). CLI_OK or CLI_FAIL after a message. */
int cli_bench_shadows(bench_opts *o);

/* --env compare (cli_bench_env.c): each material's own setting at --main-size without an
 * environment or shadows (today's light) and with both, a steady frame, a light change and an
 * environment change; DIR/env.csv and DIR/env.md (the ratios against the 1.5x targets).
 * CLI_OK or CLI_FAIL after a message. */
int cli_bench_env(bench_opts *o);

/* One case of a comparison: the light's shadows and the environment (NULL: none). */
typedef struct bench_case {
    nacre_light_shadows shadows;
    const bench_env *env;
} bench_case;
#define BENCH_COMPARE_MAX_CASES 4
#define BENCH_COMPARE_REPEATS 3
/* cli_bench_compare.c: each material's own setting at --main-size on the bench's mesh measured
 * under each of the nc cases in turn, BENCH_COMPARE_REPEATS rounds in one run, the medians of the
 * steady and moving frames kept in pts[c * BENCH_MAX_MATERIALS + i] (the other fields from the last
 * round); row(pts, i, nc) prints material i's line once it is done. Fills device with the device's
 * name; title heads the output. CLI_OK or CLI_FAIL after a message. */
int cli_bench_compare(bench_opts *o, const char *title, const bench_case *cases, int nc, bench_point *pts,
                      char *device, size_t device_len, void (*row)(const bench_point *pts, int i, int nc));

/* DIR/name opened for writing (cli_bench_compare.c); NULL after a message. */
FILE *cli_bench_open(const bench_config *cfg, const char *name);

/* mkdir DIR unless it exists; false after a message (cli_bench_report.c). */
bool cli_bench_make_dir(const char *dir);

/* The 1, 5 and 15 minute load averages ("unknown" where /proc/loadavg is not readable). */
void cli_bench_load_average(char *buf, size_t len);

/* After a sweep: DIR/peak.csv, the Pareto marks, DIR/bench.csv, DIR/summary.md and the plots,
 * with the run's wall time from run_start (bench_now_s) and the load after it. CLI_OK, or
 * CLI_FAIL when bench.csv or summary.md cannot be written or a point failed. */
int cli_bench_report(const bench_config *cfg, const nacre_peak_result *peak, bench_point *pts, int n,
                     bench_run_info *run, int failed, double run_start);

/* After a shard's sweep (--shard K/N): DIR/peak.csv, DIR/bench.csv, DIR/shard.txt and a summary
 * that says what is left to do (the fronts and targets need every point). */
int cli_bench_report_shard(const bench_config *cfg, const nacre_peak_result *peak, bench_point *pts, int n,
                           const bench_shard_info *shard, int failed);

/* DIR/bench.csv read back (bench_read_csv); -1 after a message when missing or malformed. */
int cli_bench_read_dir(const char *dir, bench_point **pts, char names[][64], int *name_count);

/* --from DIR: the analysis and plots of an earlier run, from its CSV files alone. */
int cli_bench_from_csv(bench_config *cfg, const char *dir);

/* The analysis of pts (read back or merged) into DIR: Pareto marks, DIR/summary.md, the plots. */
int cli_bench_analyse(bench_config *cfg, const char *dir, bench_point *pts, int n, int material_count,
                      const nacre_peak_result *peak, bench_run_info *run);

/* --from DIR1 DIR2 ... (cli_bench_merge.c): the shards of one plan merged into cfg->out_dir
 * (bench.csv in plan order, peak.csv the best rate of each), then analysed as --from does.
 * One directory without DIR/shard.txt is an ordinary run: cli_bench_from_csv. */
int cli_bench_merge(bench_config *cfg, const char *const *dirs, int count);

#endif
