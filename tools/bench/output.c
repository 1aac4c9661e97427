/* The bench's tables: bench.csv (one row per point; columns in docs/performance.md) and
 * peak.csv, both written to a temporary file and renamed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "csv.h"
#include "nacre/util.h"

const char *const BENCH_CSV_COLUMNS[] = {
    "group", "material", "layers", "lighting", "taps", "lightmap_size", "precision", "path", "width", "height",
    "own", "highest", "pareto", "frames", "frame_ms", "composite_ms", "gbuffer_ms", "lightmap_first_ms",
    "lightmap_ms", "lightmap_raster_ms", "dilate_ms", "propagate_ms", "moving_frames", "moving_frame_ms",
    "steady_lightmap_updates", "rmse", "psnr_db", "ssim", "max_abs", "reference", "phys_rmse", "phys_psnr_db",
    "model_rmse", "model_psnr_db", "memory_bytes", "target_bytes",
    "texture_bytes", "covered_pixels", "fetches_rgba8_per_pixel", "fetches_rgba16f_per_pixel",
    "composite_fetch_min_ms", "composite_peak_share", "propagate_fetches", "propagate_fetch_min_ms",
    "propagate_peak_share", "wall_s", "ok", "note", "base_blur", NULL};

int bench_csv_column_count(void)
{
    int n = 0;
    while (BENCH_CSV_COLUMNS[n]) ++n;
    return n;
}

static const char *GROUPS[BENCH_GROUP_COUNT] = {"grid", "knob", "family"};

static void num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, ",%.6g", v);
    else fputs(",nan", f);
}

bool bench_write_csv(const char *path, const bench_point *pts, int n)
{
    nacre_atomic_file af;
    if (!nacre_atomic_open(&af, path, NULL, 0)) return false;
    FILE *f = af.f;
    for (int c = 0; BENCH_CSV_COLUMNS[c]; ++c) fprintf(f, "%s%s", c ? "," : "", BENCH_CSV_COLUMNS[c]);
    fputc('\n', f);
    for (int i = 0; i < n; ++i) {
        const bench_point *p = &pts[i];
        const bench_setting *s = &p->set;
        fprintf(f, "%s,%s,%d,%s,%d,%d,%s,%s,%d,%d,%d,%d,%d,%d", GROUPS[s->group], p->material, p->layers,
                nacre_lighting_name(s->lighting), s->taps, s->lm_size,
                s->precision == NACRE_LIGHTMAP_FLOAT ? "rgba32f" : "rgba16f",
                s->path == NACRE_PATH_COMPUTE ? "compute" : "fragment", s->size, s->size, s->is_own, s->is_highest,
                p->pareto, p->frames);
        num(f, p->frame_ms), num(f, p->composite_ms), num(f, p->gbuffer_ms), num(f, p->lm_first_ms);
        num(f, p->lm_ms), num(f, p->lm_raster_ms), num(f, p->dilate_ms), num(f, p->propagate_ms);
        fprintf(f, ",%d", p->moving_frames);
        num(f, p->moving_frame_ms);
        fprintf(f, ",%d", p->steady_lm_updates);
        num(f, p->rmse), num(f, p->psnr_db), num(f, p->ssim), num(f, p->max_abs);
        fprintf(f, ",%s", bench_reference_kind());
        num(f, p->phys_rmse), num(f, p->phys_psnr_db), num(f, p->model_rmse), num(f, p->model_psnr_db);
        fprintf(f, ",%llu,%llu,%llu", (unsigned long long)(p->target_bytes + p->texture_bytes), (unsigned long long)p->target_bytes,
                (unsigned long long)p->texture_bytes);
        num(f, p->covered_pixels), num(f, p->fetch8_pp), num(f, p->fetch16_pp), num(f, p->composite_fetch_min_ms);
        num(f, p->composite_share), num(f, p->propagate_fetches8 + p->propagate_fetches16);
        num(f, p->propagate_fetch_min_ms), num(f, p->propagate_share), num(f, p->wall_s);
        fprintf(f, ",%d,\"", p->ok);
        for (const char *c = p->note; *c; ++c) {
            if (*c == '"') fputc('"', f); /* CSV quoting doubles quotes */
            fputc(*c, f);
        }
        fprintf(f, "\",%s\n", s->base_blur == NACRE_BASE_BLUR_PYRAMID ? "pyramid" : "taps");
    }
    return nacre_atomic_commit(&af, NULL, 0);
}

bool bench_write_peak_csv(const char *path, const nacre_peak_result *peak)
{
    nacre_atomic_file af;
    if (!nacre_atomic_open(&af, path, NULL, 0)) return false;
    FILE *f = af.f;
    fprintf(f, "pattern,stage,format,size,repeats,fetches_per_s,ms_16,ms_64\n");
    for (int pt = 0; pt < NACRE_PEAK_PATTERN_COUNT; ++pt)
        for (int s = 0; s < NACRE_PEAK_STAGE_COUNT; ++s)
            for (int t = 0; t < NACRE_PEAK_FORMAT_COUNT; ++t) {
                const nacre_peak_rate *r = &peak->rate[pt][s][t];
                fprintf(f, "%s,%s,%s,%d,%d,%.6g,%.6g,%.6g\n", nacre_peak_pattern_name((nacre_peak_pattern)pt),
                        nacre_peak_stage_name((nacre_peak_stage)s), nacre_peak_format_name((nacre_peak_format)t),
                        peak->size, peak->repeats, r->fetches_per_s, r->ms_lo, r->ms_hi);
            }
    return nacre_atomic_commit(&af, NULL, 0);
}

void bench_print_peak(FILE *f, const nacre_peak_result *peak)
{
    fprintf(f, "peak bilinear fetch rate on %s (%dx%d probe, median of %d rounds):\n", peak->device, peak->size, peak->size,
            peak->repeats);
    for (int pt = 0; pt < NACRE_PEAK_PATTERN_COUNT; ++pt)
        for (int s = 0; s < NACRE_PEAK_STAGE_COUNT; ++s)
            for (int t = 0; t < NACRE_PEAK_FORMAT_COUNT; ++t) {
                const nacre_peak_rate *r = &peak->rate[pt][s][t];
                fprintf(f, "  %-12s %-8s %-10s %8.3f G fetches/s   (16 fetches: %.2f ms, 64 fetches: %.2f ms)\n",
                        nacre_peak_pattern_name((nacre_peak_pattern)pt), nacre_peak_stage_name((nacre_peak_stage)s),
                        nacre_peak_format_name((nacre_peak_format)t), r->fetches_per_s * 1e-9, r->ms_lo, r->ms_hi);
            }
    fprintf(f, "shares of the peak are quoted against the best pattern of each stage and format\n");
}


void bench_best_peak(nacre_peak_result *into, const nacre_peak_result *other)
{
    for (int pt = 0; pt < NACRE_PEAK_PATTERN_COUNT; ++pt)
        for (int s = 0; s < NACRE_PEAK_STAGE_COUNT; ++s)
            for (int f = 0; f < NACRE_PEAK_FORMAT_COUNT; ++f)
                if (other->rate[pt][s][f].fetches_per_s > into->rate[pt][s][f].fetches_per_s)
                    into->rate[pt][s][f] = other->rate[pt][s][f];
}

/* ---- reading bench.csv back (nacre bench --from DIR: the analysis again, no measuring) ---- */

static double dbl(const char *s) { return strcmp(s, "nan") ? strtod(s, NULL) : NAN; }

/* Columns added after docs/bench/before-12/bench.csv was written (--phys): a file without them reads NaN. */
/* Columns older CSVs lack (read as nan; base_blur's as "taps"). */
static bool optional_column(const char *name)
{
    return !strncmp(name, "phys_", 5) || !strncmp(name, "model_", 6) || !strcmp(name, "base_blur");
}

/* Where each of BENCH_CSV_COLUMNS is in the header (-1: an optional one left out); the header's
 * field count, or -1 when it is not ours. */
static int header_map(char **fld, int nf, int *pos)
{
    int j = 0;
    for (int c = 0; BENCH_CSV_COLUMNS[c]; ++c) {
        if (j < nf && !strcmp(fld[j], BENCH_CSV_COLUMNS[c])) pos[c] = j++;
        else if (optional_column(BENCH_CSV_COLUMNS[c])) pos[c] = -1;
        else return -1;
    }
    return j == nf ? nf : -1;
}

int bench_read_csv(const char *path, bench_point **out, char names[][64], int *name_count)
{
    *out = NULL;
    *name_count = 0;
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[4096], *row[64], *fld[64], nan_text[] = "nan";
    int cols = bench_csv_column_count(), fields = -1, pos[64], n = 0, cap = 0;
    bench_point *pts = NULL;
    bool header = true, ok = true;
    while (ok && fgets(line, sizeof line, f)) {
        int nf = bench_csv_split(line, row, 64);
        if (header) {
            ok = cols <= 64 && (fields = header_map(row, nf, pos)) > 0;
            header = false;
            continue;
        }
        if (nf != fields) {
            ok = false;
            break;
        }
        /* fld: the fields in BENCH_CSV_COLUMNS' order, the missing ones "nan". */
        for (int c = 0; c < cols; ++c) fld[c] = pos[c] >= 0 ? row[pos[c]] : nan_text;
        if (n == cap) {
            cap = cap ? 2 * cap : 256;
            bench_point *np = realloc(pts, sizeof *np * (size_t)cap);
            if (!np) { ok = false; break; }
            pts = np;
        }
        bench_point *p = &pts[n++];
        memset(p, 0, sizeof *p);
        int c = 0;
        const char *g = fld[c++];
        p->set.group = !strcmp(g, "family") ? BENCH_FAMILY : !strcmp(g, "knob") ? BENCH_KNOB : BENCH_GRID;
        snprintf(p->material, sizeof p->material, "%s", fld[c++]);
        p->layers = atoi(fld[c++]);
        nacre_lighting l = NACRE_LIGHTING_LIGHTMAP;
        nacre_lighting_from_name(fld[c++], &l);
        p->set.lighting = l;
        p->set.taps = atoi(fld[c++]);
        p->set.lm_size = atoi(fld[c++]);
        p->set.precision = !strcmp(fld[c++], "rgba32f") ? NACRE_LIGHTMAP_FLOAT : NACRE_LIGHTMAP_HALF;
        p->set.path = !strcmp(fld[c++], "compute") ? NACRE_PATH_COMPUTE : NACRE_PATH_FRAGMENT;
        p->set.size = atoi(fld[c++]);
        c++; /* height: square */
        p->set.is_own = atoi(fld[c++]), p->set.is_highest = atoi(fld[c++]), p->pareto = atoi(fld[c++]);
        p->frames = atoi(fld[c++]);
        p->frame_ms = dbl(fld[c++]), p->composite_ms = dbl(fld[c++]), p->gbuffer_ms = dbl(fld[c++]);
        p->lm_first_ms = dbl(fld[c++]), p->lm_ms = dbl(fld[c++]), p->lm_raster_ms = dbl(fld[c++]);
        p->dilate_ms = dbl(fld[c++]), p->propagate_ms = dbl(fld[c++]);
        p->moving_frames = atoi(fld[c++]);
        p->moving_frame_ms = dbl(fld[c++]);
        p->steady_lm_updates = atoi(fld[c++]);
        p->rmse = dbl(fld[c++]), p->psnr_db = dbl(fld[c++]), p->ssim = dbl(fld[c++]), p->max_abs = dbl(fld[c++]);
        c++; /* reference */
        p->phys_rmse = dbl(fld[c++]), p->phys_psnr_db = dbl(fld[c++]);
        p->model_rmse = dbl(fld[c++]), p->model_psnr_db = dbl(fld[c++]);
        c++; /* memory_bytes = target + texture */
        p->target_bytes = strtoull(fld[c++], NULL, 10), p->texture_bytes = strtoull(fld[c++], NULL, 10);
        p->covered_pixels = dbl(fld[c++]), p->fetch8_pp = dbl(fld[c++]), p->fetch16_pp = dbl(fld[c++]);
        p->composite_fetch_min_ms = dbl(fld[c++]), p->composite_share = dbl(fld[c++]);
        /* The model's split by format is not in the CSV: the total stands in as rgba16f. */
        p->propagate_fetches16 = dbl(fld[c++]);
        p->propagate_fetch_min_ms = dbl(fld[c++]), p->propagate_share = dbl(fld[c++]);
        p->wall_s = dbl(fld[c++]);
        p->ok = atoi(fld[c++]);
        snprintf(p->note, sizeof p->note, "%s", fld[c++]);
        p->set.base_blur = !strcmp(fld[c++], "pyramid") ? NACRE_BASE_BLUR_PYRAMID : NACRE_BASE_BLUR_TAPS;
        if (p->set.group == BENCH_FAMILY) {
            p->set.material = -1, p->set.family_layers = p->layers;
        } else {
            int k;
            for (k = 0; k < *name_count; ++k)
                if (!strcmp(names[k], p->material)) break;
            if (k == *name_count && k < BENCH_MAX_MATERIALS) snprintf(names[(*name_count)++], 64, "%s", p->material);
            p->set.material = k < BENCH_MAX_MATERIALS ? k : 0;
        }
    }
    fclose(f);
    if (!ok || header) {
        free(pts);
        return -1;
    }
    *out = pts;
    return n;
}

bool bench_read_peak_csv(const char *path, nacre_peak_result *peak)
{
    FILE *f = fopen(path, "r");
    if (!f) return false;
    char line[512], *fld[9];
    int rows = 0, spiral = 0;
    /* Rows not in the file stay unmeasured (NaN), so they never count as the best. */
    for (int pt = 0; pt < NACRE_PEAK_PATTERN_COUNT; ++pt)
        for (int s = 0; s < NACRE_PEAK_STAGE_COUNT; ++s)
            for (int t = 0; t < NACRE_PEAK_FORMAT_COUNT; ++t)
                peak->rate[pt][s][t].fetches_per_s = peak->rate[pt][s][t].ms_lo = peak->rate[pt][s][t].ms_hi = NAN;
    while (fgets(line, sizeof line, f)) {
        /* 8 fields; 7 in files written before the plain pattern, whose rows are the spiral's. */
        int n = bench_csv_split(line, fld, 9);
        if ((n != 7 && n != 8) || !strcmp(fld[0], "stage") || !strcmp(fld[0], "pattern")) continue;
        char **g = n == 8 ? fld + 1 : fld;
        int pt = n == 8 && !strcmp(fld[0], nacre_peak_pattern_name(NACRE_PEAK_PLAIN)) ? NACRE_PEAK_PLAIN : NACRE_PEAK_SPIRAL;
        int s = !strcmp(g[0], "compute") ? NACRE_PEAK_COMPUTE : NACRE_PEAK_FRAGMENT;
        int t = !strcmp(g[1], "rgba16f") ? NACRE_PEAK_RGBA16F : NACRE_PEAK_RGBA8_SRGB;
        peak->size = atoi(g[2]), peak->repeats = atoi(g[3]);
        nacre_peak_rate *r = &peak->rate[pt][s][t];
        r->fetches_per_s = dbl(g[4]), r->ms_lo = dbl(g[5]), r->ms_hi = dbl(g[6]);
        rows++;
        spiral += pt == NACRE_PEAK_SPIRAL;
    }
    fclose(f);
    /* Every stage and format of the spiral at least (an old file has no more). */
    return spiral == NACRE_PEAK_STAGE_COUNT * NACRE_PEAK_FORMAT_COUNT &&
           (rows == spiral || rows == NACRE_PEAK_PATTERN_COUNT * NACRE_PEAK_STAGE_COUNT * NACRE_PEAK_FORMAT_COUNT);
}
