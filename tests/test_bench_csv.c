/* Checks the output of `nacre bench --quick`: bench.csv has exactly the documented columns
 * (each also named in docs/performance.md), every point was measured with at least 10 frames,
 * every error value is finite (the physical ones are nan: no --phys), the light maps were never
 * recomputed while only the camera moved, the peaks are positive, and the summary and plots exist.
 * The lines are split by the bench's own reader (tools/bench/csv.c), the one `nacre bench --from`
 * reads them back with.
 * usage: test_bench_csv OUT_DIR DOCS_PERFORMANCE_MD [-l | -t CASE] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "testlib.h"

/* The documented columns, in order (docs/performance.md, "CSV columns"). Kept as a copy of
 * BENCH_CSV_COLUMNS on purpose: this list is the docs' side, against which the bench's own is
 * checked, so the two must not be one. */
static const char *const COLUMNS[] = {
    "group", "material", "layers", "lighting", "taps", "lightmap_size", "precision", "path", "width", "height",
    "own", "highest", "pareto", "frames", "frame_ms", "composite_ms", "gbuffer_ms", "lightmap_first_ms",
    "lightmap_ms", "lightmap_raster_ms", "dilate_ms", "propagate_ms", "moving_frames", "moving_frame_ms",
    "steady_lightmap_updates", "rmse", "psnr_db", "ssim", "max_abs", "reference", "phys_rmse", "phys_psnr_db",
    "model_rmse", "model_psnr_db", "memory_bytes", "target_bytes",
    "texture_bytes", "covered_pixels", "fetches_rgba8_per_pixel", "fetches_rgba16f_per_pixel",
    "composite_fetch_min_ms", "composite_peak_share", "propagate_fetches", "propagate_fetch_min_ms",
    "propagate_peak_share", "wall_s", "ok", "note", "base_blur"};
enum { NCOL = sizeof COLUMNS / sizeof COLUMNS[0] };

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
    if (s) s[n] = '\0';
    fclose(f);
    return s;
}

static int column(const char *name)
{
    for (int i = 0; i < NCOL; ++i)
        if (!strcmp(COLUMNS[i], name)) return i;
    return -1;
}

/* The run's directory, the documentation, and bench.csv's header line and the rows after it. */
static const char *out_dir, *docs_path;
static char *docs, *header, *body;

static void test_columns(void)
{
    for (int i = 0; docs && i < NCOL; ++i) {
        char quoted[64];
        snprintf(quoted, sizeof quoted, "`%s`", COLUMNS[i]);
        CHECK_MSG(strstr(docs, quoted) != NULL, "column %s is not documented in %s", COLUMNS[i], docs_path);
    }
    char *f[NCOL + 4];
    int n = bench_csv_split(header, f, NCOL + 4);
    CHECK_MSG(n == NCOL, "header has %d columns, documented %d", n, NCOL);
    for (int i = 0; i < n && i < NCOL; ++i) CHECK_MSG(!strcmp(f[i], COLUMNS[i]), "column %d is %s, want %s", i, f[i], COLUMNS[i]);
}

static void test_rows(void)
{
    char *f[NCOL + 4], *save = NULL, *line;
    int n, rows = 0, family = 0, grid = 0, lightmap = 0, pareto = 0;
    const char *errors[] = {"rmse", "psnr_db", "ssim", "max_abs"};
    for (line = strtok_r(body, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        rows++;
        n = bench_csv_split(line, f, NCOL + 4);
        CHECK_MSG(n == NCOL, "row %d has %d fields", rows, n);
        if (n != NCOL) continue;
        CHECK_MSG(!strcmp(f[column("ok")], "1"), "row %d (%s %s) failed: %s", rows, f[1], f[3], f[column("note")]);
        for (size_t e = 0; e < sizeof errors / sizeof errors[0]; ++e) {
            double v = strtod(f[column(errors[e])], NULL);
            CHECK_MSG(isfinite(v), "row %d (%s %s taps %s): %s = %s", rows, f[1], f[3], f[4], errors[e], f[column(errors[e])]);
        }
        /* Without --phys the physical columns are not measured. */
        const char *phys[] = {"phys_rmse", "phys_psnr_db", "model_rmse", "model_psnr_db"};
        for (size_t e = 0; e < sizeof phys / sizeof phys[0]; ++e)
            CHECK_MSG(!strcmp(f[column(phys[e])], "nan"), "row %d: %s = %s without --phys", rows, phys[e],
                      f[column(phys[e])]);
        double ssim = strtod(f[column("ssim")], NULL), rmse = strtod(f[column("rmse")], NULL);
        CHECK_MSG(ssim <= 1 + 1e-9 && ssim > -1 && rmse >= 0, "row %d: ssim %g rmse %g", rows, ssim, rmse);
        CHECK_MSG(atoi(f[column("frames")]) >= 10, "row %d: %s frames", rows, f[column("frames")]);
        CHECK_MSG(strtod(f[column("frame_ms")], NULL) > 0, "row %d: frame_ms %s", rows, f[column("frame_ms")]);
        CHECK_MSG(strtoull(f[column("memory_bytes")], NULL, 10) > 0, "row %d: memory", rows);
        double share = strtod(f[column("composite_peak_share")], NULL);
        CHECK_MSG(isfinite(share) && share > 0, "row %d: peak share %g", rows, share);
        /* Behaviour, not timing: with a fixed light the camera alone never recomputes light maps. */
        CHECK_MSG(!strcmp(f[column("steady_lightmap_updates")], "0"), "row %d: %s light-map updates while only the camera moved",
                  rows, f[column("steady_lightmap_updates")]);
        /* one layer has no light maps (its only layer is lit per pixel): nothing to time */
        if (!strcmp(f[column("lighting")], "lightmap") && atoi(f[column("layers")]) > 1) {
            lightmap++;
            CHECK_MSG(strtod(f[column("lightmap_ms")], NULL) > 0, "row %d: no light-map time with the light moving", rows);
        }
        family += !strcmp(f[0], "family");
        grid += !strcmp(f[0], "grid");
        pareto += !strcmp(f[column("pareto")], "1");
    }
    CHECK_MSG(rows >= 20, "only %d rows", rows);
    CHECK_MSG(family >= 7, "%d family rows (1..64 layers)", family);
    CHECK(grid > 0 && lightmap > 0 && pareto > 0);
}

static void test_peak(void)
{
    char path[4096], *f[9], *save = NULL;
    snprintf(path, sizeof path, "%s/peak.csv", out_dir);
    char *peak = read_all(path);
    CHECK_MSG(peak != NULL, "no %s", path);
    int peaks = 0;
    for (char *l = peak ? strtok_r(peak, "\n", &save) : NULL; l; l = strtok_r(NULL, "\n", &save)) {
        if (!strncmp(l, "pattern,", 8)) continue;
        int n = bench_csv_split(l, f, 9);
        /* The plain 2D row first (the device's limit), then the engine's array spiral. */
        const char *want = peaks < 4 ? "plain-2d" : "array-spiral";
        CHECK_MSG(n == 8 && !strcmp(f[0], want) && strtod(f[5], NULL) > 0, "peak row %d \"%s\" (%s)", peaks, l, want);
        peaks++;
    }
    CHECK_MSG(peaks == 8, "%d peak rows (plain and spiral x compute and fragment x rgba8-srgb and rgba16f)", peaks);
    free(peak);
}

static void test_summary(void)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/summary.md", out_dir);
    char *summary = read_all(path);
    CHECK_MSG(summary && strstr(summary, "Pareto") && strstr(summary, "Recommended default"), "summary %s", path);
    CHECK_MSG(summary && strstr(summary, "| plain-2d | compute |") && strstr(summary, "| array-spiral | fragment |") &&
                  strstr(summary, "against the best pattern"),
              "summary %s: the peak table lacks a pattern's rows", path);
    free(summary);
    /* Plots when gnuplot is there; the run says so either way. */
    if (system("command -v gnuplot >/dev/null 2>&1") == 0) {
        const char *plots[] = {"perf_error_heart.png", "perf_layers.png"};
        for (int i = 0; i < 2; ++i) {
            snprintf(path, sizeof path, "%s/%s", out_dir, plots[i]);
            FILE *p = fopen(path, "rb");
            long size = 0;
            if (p) fseek(p, 0, SEEK_END), size = ftell(p), fclose(p);
            CHECK_MSG(size > 1000, "%s: %ld bytes", path, size);
        }
    }
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "bench_csv");
    if (argc < 3) {
        fprintf(stderr, "usage: test_bench_csv OUT_DIR DOCS_PERFORMANCE_MD [-l | -t CASE]\n");
        return 2;
    }
    out_dir = argv[1], docs_path = argv[2];
    char path[4096];
    snprintf(path, sizeof path, "%s/bench.csv", out_dir);
    char *csv = read_all(path);
    CHECK_MSG(csv != NULL, "cannot read %s", path);
    docs = read_all(docs_path);
    CHECK_MSG(docs != NULL, "cannot read %s", docs_path);
    if (!csv) return nt_finish("bench_csv");
    /* The header is the first line; the rows follow. */
    header = csv + strspn(csv, "\n");
    body = header + strcspn(header, "\n");
    if (*body) *body++ = '\0';
    NT_RUN(test_columns);
    NT_RUN(test_rows);
    NT_RUN(test_peak);
    NT_RUN(test_summary);
    free(csv);
    free(docs);
    return nt_finish("bench_csv");
}
