/* Internal to nacre bench: the parts of tools/cli/cli_bench.c's command, one job each.
 * cli_bench_opts.c parses the command line, cli_bench.c runs the sweep, cli_bench_report.c
 * writes what a sweep (or --from DIR) gives. */
#ifndef NACRE_CLI_BENCH_H
#define NACRE_CLI_BENCH_H

#include <stdbool.h>
#include <stddef.h>

#include "bench/bench.h"

typedef struct bench_opts {
    bench_config cfg;
    const char *device, *textures, *from;
    bool validate, sizes_given, frames_given, list;
    bool materials_default; /* no --materials: the sample materials, run from the source root */
    char materials_buf[4096];
} bench_opts;

/* Fills o from argv (argv[0] is "bench"): CLI_OK, CLI_USAGE after a message, or -1 when
 * --help printed the usage. */
int cli_bench_parse(int argc, char **argv, bench_opts *o);

/* The 1, 5 and 15 minute load averages ("unknown" where /proc/loadavg is not readable). */
void cli_bench_load_average(char *buf, size_t len);

/* After a sweep: DIR/peak.csv, the Pareto marks, DIR/bench.csv, DIR/summary.md and the plots,
 * with the run's wall time from run_start (bench_now_s) and the load after it. CLI_OK, or
 * CLI_FAIL when bench.csv or summary.md cannot be written or a point failed. */
int cli_bench_report(const bench_config *cfg, const nacre_peak_result *peak, bench_point *pts, int n,
                     bench_run_info *run, int failed, double run_start);

/* --from DIR: the analysis and plots of an earlier run, from its CSV files alone. */
int cli_bench_from_csv(bench_config *cfg, const char *dir);

#endif
