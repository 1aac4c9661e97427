/* Checker for the sharded-bench tests: two bench.csv files hold the same points with the same
 * values in every column except the timing ones, which differ from run to run (the GPU and
 * host times, the peak-share columns made from the peak measured by each process, and the
 * Pareto marks made from the times). Lines are split by the bench's own reader (csv.c).
 * usage: bench_csv_same A.csv B.csv   exit 0: same, 1: they differ (each difference printed),
 * 2: a file is unreadable or not a bench.csv. */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

static const char *const TIMING[] = {
    "pareto", "frame_ms", "composite_ms", "gbuffer_ms", "lightmap_first_ms", "lightmap_ms", "lightmap_raster_ms",
    "dilate_ms", "propagate_ms", "moving_frame_ms", "composite_fetch_min_ms", "composite_peak_share",
    "propagate_fetch_min_ms", "propagate_peak_share", "wall_s"};
enum { MAX_FIELDS = 64, LINE = 4096 };

static bool is_timing(const char *col)
{
    for (size_t i = 0; i < sizeof TIMING / sizeof TIMING[0]; ++i)
        if (!strcmp(col, TIMING[i])) return true;
    return false;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: bench_csv_same A.csv B.csv\n");
        return 2;
    }
    FILE *fa = fopen(argv[1], "r"), *fb = fopen(argv[2], "r");
    if (!fa || !fb) {
        fprintf(stderr, "bench_csv_same: cannot read %s\n", fa ? argv[2] : argv[1]);
        return 2;
    }
    static char la[LINE], lb[LINE], head[LINE];
    char *fa_[MAX_FIELDS], *fb_[MAX_FIELDS], *cols[MAX_FIELDS];
    if (!fgets(head, sizeof head, fa) || !fgets(lb, sizeof lb, fb) || strcmp(head, lb)) {
        fprintf(stderr, "bench_csv_same: the headers differ (or a file is empty)\n");
        return 2;
    }
    int ncol = bench_csv_split(head, cols, MAX_FIELDS), compared = 0, diffs = 0, row = 0;
    if (ncol < 2 || strcmp(cols[0], "group")) {
        fprintf(stderr, "bench_csv_same: %s is not a bench.csv\n", argv[1]);
        return 2;
    }
    for (;;) {
        bool ea = !fgets(la, sizeof la, fa), eb = !fgets(lb, sizeof lb, fb);
        if (ea || eb) {
            if (ea != eb) {
                printf("%s has more rows than %s (after %d)\n", ea ? argv[2] : argv[1], ea ? argv[1] : argv[2], row);
                diffs++;
            }
            break;
        }
        row++;
        int na = bench_csv_split(la, fa_, MAX_FIELDS), nb = bench_csv_split(lb, fb_, MAX_FIELDS);
        if (na != ncol || nb != ncol) {
            printf("row %d: %d and %d fields, the header has %d\n", row, na, nb, ncol);
            diffs++;
            continue;
        }
        for (int c = 0; c < ncol; ++c) {
            if (is_timing(cols[c])) continue;
            compared += row == 1;
            if (strcmp(fa_[c], fb_[c])) {
                printf("row %d (%s %s taps=%s): %s is %s and %s\n", row, fa_[1], fa_[3], fa_[4], cols[c], fa_[c], fb_[c]);
                diffs++;
            }
        }
    }
    fclose(fa);
    fclose(fb);
    printf("bench_csv_same: %d rows, %d columns compared (%d timing columns left out): %d difference(s)\n", row,
           compared, ncol - compared, diffs);
    return diffs ? 1 : 0;
}
