/* Plots with gnuplot: for each plot a data file and a .gp script are written to the output
 * directory (so a plot can be restyled and redrawn without rerunning the sweep), then gnuplot
 * makes the PNG. Without gnuplot the CSV still stands and the caller says the plots were
 * skipped. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

static const char *const MODE_COLOUR[NACRE_LIGHTING_COUNT] = {"#1f77b4", "#d62728", "#2ca02c"};

static bool have_gnuplot(void) { return system("command -v gnuplot >/dev/null 2>&1") == 0; }

static FILE *open_in(const char *dir, const char *name, char *path, size_t len)
{
    snprintf(path, len, "%s/%s", dir, name);
    return fopen(path, "w");
}

static bool run_gnuplot(const char *dir, const char *script)
{
    char cmd[2600];
    snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot '%s' 2>gnuplot.log", dir, script);
    return system(cmd) == 0;
}

/* Error against time for one material at one size: one series per lighting mode, the
 * Pareto front as a line through its points. */
static bool error_plot(const char *dir, const bench_point *pts, int n, int material, int size, const char *name)
{
    char path[1200], dat[128], gp[128];
    snprintf(dat, sizeof dat, "perf_error_%s.dat", name);
    snprintf(gp, sizeof gp, "perf_error_%s.gp", name);
    FILE *f = open_in(dir, dat, path, sizeof path);
    if (!f) return false;
    /* gnuplot merges the blank lines around an empty block, so only non-empty blocks get an
     * index: index[block] is the one the plot names. */
    int count[NACRE_LIGHTING_COUNT + 1] = {0}, index[NACRE_LIGHTING_COUNT + 1] = {0}, written = 0;
    for (int block = 0; block <= NACRE_LIGHTING_COUNT; ++block) {
        fprintf(f, "# %s\n", block < NACRE_LIGHTING_COUNT ? nacre_lighting_name((nacre_lighting)block) : "pareto");
        /* The front sorted by time, so its line is drawn left to right. */
        double last = -1;
        for (;;) {
            const bench_point *next = NULL;
            for (int i = 0; i < n; ++i) {
                const bench_point *p = &pts[i];
                if (p->set.group != BENCH_GRID || p->set.material != material || p->set.size != size || !p->ok ||
                    !isfinite(p->psnr_db) || !(p->frame_ms > last))
                    continue;
                if (block < NACRE_LIGHTING_COUNT ? (int)p->set.lighting != block : !p->pareto) continue;
                if (!next || p->frame_ms < next->frame_ms) next = p;
            }
            if (!next) break;
            char lm[16] = "";
            if (next->set.lm_size > 0) snprintf(lm, sizeof lm, "/%d", next->set.lm_size);
            fprintf(f, "%.6g %.6g %d %d \"%d%s%s%s\"\n", next->frame_ms, next->psnr_db, next->set.taps, next->set.lm_size,
                    next->set.taps, lm, next->set.base_blur == NACRE_BASE_BLUR_PYRAMID ? "p" : "",
                    next->set.is_highest ? "*" : next->set.is_own ? "o" : "");
            count[block]++;
            last = next->frame_ms;
        }
        if (count[block]) fprintf(f, "\n\n"), index[block] = written++;
    }
    fclose(f);
    f = open_in(dir, gp, path, sizeof path);
    if (!f) return false;
    fprintf(f, "# nacre bench: error against time, %s at %dx%d (data: %s)\n", name, size, size, dat);
    fprintf(f, "set terminal pngcairo size 900,600 font 'sans,10'\nset output 'perf_error_%s.png'\n", name);
    fprintf(f, "set title '%s, %dx%d: PSNR against the reference vs steady frame time (labels: taps/light-map size; p base pyramid, * highest, o own)'\n",
            name, size, size);
    fprintf(f, "set xlabel 'GPU ms per frame (fixed light)'\nset ylabel 'PSNR (dB, linear RGB)'\nset logscale x\n"
               "set grid\nset key bottom right\n");
    fprintf(f, "plot ");
    bool first = true;
    for (int b = 0; b < NACRE_LIGHTING_COUNT; ++b) {
        if (!count[b]) continue;
        fprintf(f, "%s'%s' index %d using 1:2 with points pt 7 ps 1.2 lc rgb '%s' title '%s', \\\n"
                   "     '' index %d using 1:2:5 with labels offset 0.8,0.5 font ',7' tc rgb '%s' notitle",
                first ? "" : ", \\\n     ", dat, index[b], MODE_COLOUR[b], nacre_lighting_name((nacre_lighting)b), index[b],
                MODE_COLOUR[b]);
        first = false;
    }
    if (count[NACRE_LIGHTING_COUNT])
        fprintf(f, "%s'%s' index %d using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb 'black' title 'Pareto front'",
                first ? "" : ", \\\n     ", dat, index[NACRE_LIGHTING_COUNT]);
    fprintf(f, "\n");
    fclose(f);
    return first ? true : run_gnuplot(dir, gp);
}

/* Milliseconds against layer count: per size and path, measured composite time and its
 * fetch-bound minimum. */
static bool layers_plot(const char *dir, const bench_config *cfg, const bench_point *pts, int n)
{
    char path[1200];
    FILE *f = open_in(dir, "perf_layers.dat", path, sizeof path);
    if (!f) return false;
    int blocks = 0, index[2 * BENCH_MAX_SIZES] = {0}, written = 0; /* index: as in error_plot */
    char titles[2 * BENCH_MAX_SIZES][64];
    for (int pth = NACRE_PATH_FRAGMENT; pth <= NACRE_PATH_COMPUTE; ++pth)
        for (int si = 0; si < cfg->size_count; ++si) {
            int rows = 0;
            fprintf(f, "# %s %d: layers composite_ms fetch_min_ms frame_ms moving_ms\n",
                    pth == NACRE_PATH_COMPUTE ? "compute" : "fragment", cfg->sizes[si]);
            for (int L = 1; L <= 64; L *= 2)
                for (int i = 0; i < n; ++i) {
                    const bench_point *p = &pts[i];
                    if (p->set.group == BENCH_FAMILY && p->ok && p->set.family_layers == L && (int)p->set.path == pth &&
                        p->set.size == cfg->sizes[si]) {
                        fprintf(f, "%d %.6g %.6g %.6g %.6g\n", L, p->composite_ms, p->composite_fetch_min_ms, p->frame_ms,
                                p->moving_frame_ms);
                        rows++;
                        break;
                    }
                }
            if (rows) fprintf(f, "\n\n"), index[blocks] = written++;
            snprintf(titles[blocks], sizeof titles[0], "%s %dx%d", pth == NACRE_PATH_COMPUTE ? "compute" : "fragment",
                     cfg->sizes[si], cfg->sizes[si]);
            if (!rows) titles[blocks][0] = '\0';
            blocks++;
        }
    fclose(f);
    f = open_in(dir, "perf_layers.gp", path, sizeof path);
    if (!f) return false;
    fprintf(f, "# nacre bench: composite ms against layer count (data: perf_layers.dat)\n");
    fprintf(f, "set terminal pngcairo size 900,600 font 'sans,10'\nset output 'perf_layers.png'\n");
    fprintf(f, "set title 'Composite GPU ms against layer count (generated family); dashed: fetch-bound minimum'\n");
    fprintf(f, "set xlabel 'layers'\nset ylabel 'GPU ms (composite pass)'\nset logscale xy\nset xtics (1,2,4,8,16,32,64)\n"
               "set grid\nset key top left\n");
    fprintf(f, "plot ");
    bool first = true;
    for (int b = 0; b < blocks; ++b) {
        if (!titles[b][0]) continue;
        fprintf(f, "%s'perf_layers.dat' index %d using 1:2 with linespoints lw 2 pt 7 lc %d title '%s', \\\n"
                   "     '' index %d using 1:3 with lines dt 2 lc %d notitle",
                first ? "" : ", \\\n     ", index[b], b + 1, titles[b], index[b], b + 1);
        first = false;
    }
    fprintf(f, "\n");
    fclose(f);
    return first ? true : run_gnuplot(dir, "perf_layers.gp");
}

bool bench_plots(const char *out_dir, const bench_config *cfg, const bench_point *pts, int n, char *msg, size_t msg_len)
{
    if (!have_gnuplot()) {
        snprintf(msg, msg_len, "gnuplot not found: plots skipped (the CSV is complete; apt-get install gnuplot-nox)");
        return false;
    }
    bool ok = true;
    int made = 0;
    for (int mi = 0; mi < cfg->material_count && cfg->grid; ++mi) {
        const char *name = NULL;
        for (int i = 0; i < n && !name; ++i)
            if (pts[i].set.material == mi) name = pts[i].material;
        if (!name) continue;
        if (error_plot(out_dir, pts, n, mi, cfg->main_size, name)) made++;
        else ok = false;
    }
    if (cfg->family) {
        if (layers_plot(out_dir, cfg, pts, n)) made++;
        else ok = false;
    }
    snprintf(msg, msg_len, ok ? "%d plot(s) written (perf_*.png, scripts perf_*.gp)"
                              : "%d plot(s) written; gnuplot failed on some (see gnuplot.log)",
             made);
    return ok;
}

bool bench_plot_anim(const char *out_dir, const bench_anim_row *rows, int n, char *msg, size_t msg_len)
{
    if (!have_gnuplot()) {
        snprintf(msg, msg_len, "gnuplot not found: anim_frames.png skipped (anim_frames.csv is complete)");
        return false;
    }
    char path[1200];
    FILE *f = open_in(out_dir, "anim_frames.gp", path, sizeof path);
    if (!f) {
        snprintf(msg, msg_len, "cannot write %s", path);
        return false;
    }
    /* anim_frames.csv: clip time, then one column of GPU ms per row (material) */
    fprintf(f, "set terminal pngcairo size 900,500\nset output 'anim_frames.png'\nset datafile separator ','\n"
               "set key outside right\nset xlabel 'clip time (s)'\nset ylabel 'GPU ms per frame'\n"
               "set title 'Frame time over the clip, the mesh posed every frame (%dx%d)'\nplot ",
            rows[0].size, rows[0].size);
    for (int i = 0; i < n; ++i)
        fprintf(f, "%s'anim_frames.csv' skip 1 using 1:%d with linespoints title '%s, %d layer%s'", i ? ", " : "",
                i + 2, rows[i].material, rows[i].layers, rows[i].layers == 1 ? "" : "s");
    fprintf(f, "\n");
    fclose(f);
    bool ok = run_gnuplot(out_dir, "anim_frames.gp");
    snprintf(msg, msg_len, ok ? "anim_frames.png written (script anim_frames.gp)" : "gnuplot failed on anim_frames.gp (see gnuplot.log)");
    return ok;
}
