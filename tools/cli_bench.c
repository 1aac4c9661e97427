/* nacre bench: error against run time over the quality settings, the layer-count sweep and
 * the device's fetch limit. The work is in tools/bench/; this file parses the command line and
 * runs the sweep in order: peak, then each point (reference, GPU frames, metrics), then the
 * analysis and the outputs. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bench/bench.h"
#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre bench [options]\n"
            "\n"
            "Sweeps the quality settings (lighting mode x taps x light-map size, shading path, light-map\n"
            "precision, resolution) of each sample material, and the layer count of a generated family\n"
            "of 1..64-layer materials. Each point: median GPU ms per pass and per frame over the timed\n"
            "frames (after warm-up), the light-map passes on the first frame and with the light moving\n"
            "every frame, the error against the converged CPU reference of the same view (RMSE, PSNR,\n"
            "SSIM), memory, and the share of the peak bilinear fetch rate. Writes DIR/bench.csv,\n"
            "DIR/peak.csv, DIR/summary.md (targets met or missed) and gnuplot plots DIR/perf_*.png.\n"
            "References are cached in DIR/ref/; delete it to render them again. docs/performance.md\n"
            "documents the columns and the fetch model.\n"
            "\n"
            "  --quick               tiny sizes and a few settings: the CI smoke test (under 2 minutes)\n"
            "  --peak                only measure the peak fetch rate, print it and write DIR/peak.csv\n"
            "  --list                print the points the sweep would measure, and exit\n"
            "  --from DIR            measure nothing: redo the summary and plots from DIR/bench.csv\n"
            "  -o, --out DIR         output directory (default bench-out)\n"
            "  --materials A,B,...   material files (default materials/{heart,skin,alien,jelly,deep32}.json)\n"
            "  --sizes N,N,...       square image sizes (default 256,512,1024; --quick: 48)\n"
            "  --main-size N         the size that gets the full grid and the extra knobs (default 256;\n"
            "                        the other sizes get the own, highest and cheapest settings)\n"
            "  --frames N            timed frames per point, at least 10 (default 10)\n"
            "  --warmup N            warm-up frames before them, the first included (default 2)\n"
            "  --moving-frames N     frames with the light moving, light-map mode (default 3)\n"
            "  --no-family           leave out the layer-count sweep\n"
            "  --no-grid             leave out the sample materials\n"
            "  --no-plots            leave out the plots\n"
            "  --textures DIR        maps for the generated family (default: the first material's\n"
            "                        directory + /textures)\n"
            "  --mesh NAME|FILE      sphere, plane, cube, heart (default) or a .gltf/.glb file\n"
            "  --view YAW,PITCH      camera of the measured view, degrees (default 0,15)\n"
            "  --light YAW,PITCH     directional light, degrees (default 35,40)\n"
            "  --ref-tolerance T     reference disc-integral tolerance (default 1e-3)\n"
            "  --ref-lightmap-size N reference light-map size; 0: nacre ref's own default (default: 512,\n"
            "                        or 8192 / layers if smaller, at least 256; --quick 128)\n"
            "  --ref-budget S        skip a reference projected to take over S seconds; its points get\n"
            "                        no error values (default 600; 0: no limit)\n"
            "  --peak-size N         fetch probe size in pixels per side (default 512; --quick 128)\n"
            "  --device SUBSTRING    pick the Vulkan device by name (also NACRE_DEVICE)\n"
            "  --validate            Khronos validation; any error fails the run (also NACRE_VALIDATE=1)\n");
}

static const char *const DEFAULT_MATERIALS[] = {"materials/heart.json", "materials/skin.json", "materials/alien.json",
                                                "materials/jelly.json", "materials/deep32.json"};

typedef struct bench_opts {
    bench_config cfg;
    const char *device, *textures, *from;
    bool validate, sizes_given, frames_given, list;
    char materials_buf[4096];
} bench_opts;

static int parse_list(const char *s, int *out, int max, int lo, int hi)
{
    int n = 0;
    char buf[256];
    if (strlen(s) >= sizeof buf) return 0;
    strcpy(buf, s);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        if (n == max || !cli_parse_int(tok, lo, hi, &out[n])) return 0;
        n++;
    }
    return n;
}

static int parse(int argc, char **argv, bench_opts *o)
{
    memset(o, 0, sizeof *o);
    bench_config *c = &o->cfg;
    c->out_dir = "bench-out";
    c->mesh = "heart";
    c->frames = 10, c->warmup = 2, c->moving_frames = -1;
    c->family = c->grid = c->plots = true;
    c->main_size = 256;
    c->view = (bench_view){0, 15, 35, 40};
    c->ref_tolerance = -1, c->ref_lightmap_size = -2, c->ref_budget_s = 600;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        static const char *const flags[] = {"--quick", "--peak", "--no-family", "--no-grid", "--no-plots", "--validate",
                                            "--list"};
        bool flag = false;
        for (size_t k = 0; k < sizeof flags / sizeof flags[0]; ++k) flag |= !strcmp(a, flags[k]);
        if (flag) {
            if (!strcmp(a, "--quick")) c->quick = true;
            else if (!strcmp(a, "--peak")) c->peak_only = true;
            else if (!strcmp(a, "--no-family")) c->family = false;
            else if (!strcmp(a, "--no-grid")) c->grid = false;
            else if (!strcmp(a, "--no-plots")) c->plots = false;
            else if (!strcmp(a, "--list")) o->list = true;
            else o->validate = true;
            continue;
        }
        if (a[0] != '-') {
            return cli_fail(CLI_USAGE, "bench: unexpected argument \"%s\" (materials go in --materials A,B)", a);
        }
        if (i + 1 >= argc) return cli_fail(CLI_USAGE, "bench: %s needs a value", a);
        const char *v = argv[++i];
        float f2[2];
        if (!strcmp(a, "-o") || !strcmp(a, "--out")) c->out_dir = v;
        else if (!strcmp(a, "--materials")) {
            if (strlen(v) >= sizeof o->materials_buf) return cli_fail(CLI_USAGE, "bench: --materials list too long");
            strcpy(o->materials_buf, v);
            c->material_count = 0;
            for (char *tok = strtok(o->materials_buf, ","); tok; tok = strtok(NULL, ",")) {
                if (c->material_count == BENCH_MAX_MATERIALS) {
                    return cli_fail(CLI_USAGE, "bench: at most %d materials", BENCH_MAX_MATERIALS);
                }
                c->materials[c->material_count++] = tok;
            }
        } else if (!strcmp(a, "--sizes")) {
            if (!(c->size_count = parse_list(v, c->sizes, BENCH_MAX_SIZES, 16, 4096))) {
                return cli_fail(CLI_USAGE, "bench: --sizes wants up to %d sizes from 16 to 4096, like 256,512, got \"%s\"",
                                BENCH_MAX_SIZES, v);
            }
            o->sizes_given = true;
        } else if (!strcmp(a, "--main-size")) {
            if (!cli_parse_int(v, 16, 4096, &c->main_size)) {
                return cli_fail(CLI_USAGE, "bench: --main-size wants 16..4096, got \"%s\"", v);
            }
        } else if (!strcmp(a, "--frames")) {
            if (!cli_parse_int(v, 10, 500, &c->frames)) {
                return cli_fail(CLI_USAGE, "bench: --frames wants 10..500 (medians need at least 10), got \"%s\"", v);
            }
            o->frames_given = true;
        } else if (!strcmp(a, "--warmup")) {
            if (!cli_parse_int(v, 1, 100, &c->warmup)) {
                return cli_fail(CLI_USAGE, "bench: --warmup wants 1..100, got \"%s\"", v);
            }
        } else if (!strcmp(a, "--moving-frames")) {
            if (!cli_parse_int(v, 1, 500, &c->moving_frames)) {
                return cli_fail(CLI_USAGE, "bench: --moving-frames wants 1..500, got \"%s\"", v);
            }
        } else if (!strcmp(a, "--textures")) o->textures = v;
        else if (!strcmp(a, "--from")) o->from = v;
        else if (!strcmp(a, "--mesh")) c->mesh = v;
        else if (!strcmp(a, "--view") || !strcmp(a, "--light")) {
            if (cli_parse_floats(v, f2, 2) != 2) {
                return cli_fail(CLI_USAGE, "bench: %s wants YAW,PITCH in degrees, got \"%s\"", a, v);
            }
            if (!strcmp(a, "--view")) c->view.yaw = f2[0], c->view.pitch = f2[1];
            else c->view.light_yaw = f2[0], c->view.light_pitch = f2[1];
        } else if (!strcmp(a, "--ref-tolerance")) {
            char *end;
            errno = 0;
            c->ref_tolerance = strtod(v, &end);
            if (*end || errno || !(c->ref_tolerance > 0) || c->ref_tolerance > 0.1) {
                return cli_fail(CLI_USAGE, "bench: --ref-tolerance wants a number in (0, 0.1], got \"%s\"", v);
            }
        } else if (!strcmp(a, "--ref-lightmap-size")) {
            if (!cli_parse_int(v, 0, 16384, &c->ref_lightmap_size)) {
                return cli_fail(CLI_USAGE, "bench: --ref-lightmap-size wants 0..16384, got \"%s\"", v);
            }
        } else if (!strcmp(a, "--ref-budget")) {
            int b;
            if (!cli_parse_int(v, 0, 1000000, &b)) {
                return cli_fail(CLI_USAGE, "bench: --ref-budget wants seconds (0: no limit), got \"%s\"", v);
            }
            c->ref_budget_s = b;
        } else if (!strcmp(a, "--peak-size")) {
            if (!cli_parse_int(v, 16, 8192, &c->peak_size)) {
                return cli_fail(CLI_USAGE, "bench: --peak-size wants 16..8192, got \"%s\"", v);
            }
        } else if (!strcmp(a, "--device")) o->device = v;
        else {
            return cli_fail(CLI_USAGE, "bench: unknown option \"%s\" (try nacre bench --help)", a);
        }
    }
    if (!c->material_count) {
        c->material_count = (int)(sizeof DEFAULT_MATERIALS / sizeof DEFAULT_MATERIALS[0]);
        for (int i = 0; i < c->material_count; ++i) c->materials[i] = DEFAULT_MATERIALS[i];
    }
    if (!o->sizes_given) {
        static const int full[] = {256, 512, 1024};
        if (c->quick) c->sizes[0] = 48, c->size_count = 1;
        else memcpy(c->sizes, full, sizeof full), c->size_count = 3;
    }
    if (c->quick && c->main_size == 256) c->main_size = c->sizes[0];
    if (c->moving_frames < 0) c->moving_frames = 3;
    if (c->ref_tolerance < 0) c->ref_tolerance = 1e-3;
    if (c->ref_lightmap_size == -2) c->ref_lightmap_size = c->quick ? 128 : -1;
    if (!c->peak_size) c->peak_size = c->quick ? 128 : 512;
    c->peak_repeats = c->quick ? 3 : 9;
    return CLI_OK;
}

/* Progress of a reference render, shown on the sweep's bar. */
typedef struct ref_progress_ctx {
    bench_progress *bar;
    double weight;
} ref_progress_ctx;

static bool on_ref_progress(void *user, double fraction)
{
    ref_progress_ctx *r = user;
    bench_progress_show(r->bar, NULL, fraction, r->weight);
    return true;
}

/* Rough relative cost of a point, for the time-left estimate only. */
static double weight_of(const bench_setting *s, const nacre_material *m)
{
    double px = (double)s->size * s->size / (256.0 * 256.0);
    int layers = m ? m->layer_count : s->family_layers;
    double lm = s->lighting == NACRE_LIGHTING_LIGHTMAP ? (double)s->lm_size * s->lm_size / (256.0 * 256.0) * layers : 0;
    return 0.3 + 0.02 * (px * layers * (1 + s->taps / 6.0) + lm);
}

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

/* Fills the derived columns of a measured point: error and the fetch model. */
static void derive(bench_point *pt, const nacre_material *m_used, const nacre_image *img, const nacre_image *ref,
                   const nacre_mesh *mesh)
{
    bench_error e;
    bench_compare(img, ref, &e);
    pt->rmse = e.rmse, pt->psnr_db = e.psnr_db, pt->ssim = e.ssim, pt->max_abs = e.max_abs;
    long covered = 0;
    for (size_t i = 0; i < (size_t)img->width * img->height; ++i) covered += img->rgba[4 * i + 3] > 0;
    pt->covered_pixels = (double)covered;
    bench_fetches cf = bench_composite_fetches(m_used);
    pt->fetch8_pp = cf.rgba8, pt->fetch16_pp = cf.rgba16f;
    bench_fetches pf = bench_propagate_fetches(m_used, !mesh->uv_density_uniform);
    pt->propagate_fetches8 = pf.rgba8, pt->propagate_fetches16 = pf.rgba16f;
}

/* Shares of the peak, once the peak is known (measured before and after the sweep; the higher
 * rate of each is the device's limit as best observed). */
static void apply_peak(bench_point *pts, int n, const nacre_peak_result *peak)
{
    for (int i = 0; i < n; ++i) {
        bench_point *pt = &pts[i];
        bench_fetches cf = {pt->fetch8_pp, pt->fetch16_pp}, pf = {pt->propagate_fetches8, pt->propagate_fetches16};
        double p8 = bench_peak_rate(peak, pt->set.path, NACRE_PEAK_RGBA8_SRGB);
        double p16 = bench_peak_rate(peak, pt->set.path, NACRE_PEAK_RGBA16F);
        pt->composite_fetch_min_ms = bench_fetch_ms(cf, pt->covered_pixels, p8, p16);
        pt->composite_share = pt->composite_ms > 0 ? pt->composite_fetch_min_ms / pt->composite_ms : NAN;
        /* Propagation is a compute pass whatever the shading path. */
        pt->propagate_fetch_min_ms = bench_fetch_ms(pf, 1, peak->rate[NACRE_PEAK_COMPUTE][NACRE_PEAK_RGBA8_SRGB].fetches_per_s,
                                                    peak->rate[NACRE_PEAK_COMPUTE][NACRE_PEAK_RGBA16F].fetches_per_s);
        pt->propagate_share = pt->propagate_ms > 0 ? pt->propagate_fetch_min_ms / pt->propagate_ms : NAN;
    }
}

static void best_peak(nacre_peak_result *into, const nacre_peak_result *other)
{
    for (int s = 0; s < NACRE_PEAK_STAGE_COUNT; ++s)
        for (int f = 0; f < NACRE_PEAK_FORMAT_COUNT; ++f)
            if (other->rate[s][f].fetches_per_s > into->rate[s][f].fetches_per_s) into->rate[s][f] = other->rate[s][f];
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

static void load_average(char *buf, size_t len)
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

static bool make_dir(const char *d)
{
    if (mkdir(d, 0777) == 0 || errno == EEXIST) return true;
    cli_error("bench: cannot create %s: %s", d, strerror(errno));
    return false;
}

/* --from DIR: the analysis and plots of an earlier run, from its CSV files alone. */
static int from_csv(bench_config *cfg, const char *dir)
{
    char path[1200], names[BENCH_MAX_MATERIALS][64];
    int count = 0;
    bench_point *pts = NULL;
    snprintf(path, sizeof path, "%s/bench.csv", dir);
    int n = bench_read_csv(path, &pts, names, &count);
    if (n < 0) return cli_fail(CLI_FAIL, "bench: %s is missing or not a bench.csv of this version", path);
    bench_run_info run = {.device = "(see bench.csv)", .from_csv = true};
    nacre_peak_result peak = {0};
    snprintf(path, sizeof path, "%s/peak.csv", dir);
    bool have_peak = bench_read_peak_csv(path, &peak);
    snprintf(path, sizeof path, "%s/peak-before.csv", dir);
    bool before = bench_read_peak_csv(path, &run.peak_before);
    snprintf(path, sizeof path, "%s/peak-after.csv", dir);
    run.have_after = before && bench_read_peak_csv(path, &run.peak_after);
    if (!have_peak) cli_error("bench: no %s/peak.csv: the peak table will be empty", dir);
    /* The sweep's shape from its rows: sizes, the main size (most grid points), groups. */
    cfg->out_dir = dir;
    cfg->material_count = count;
    cfg->size_count = 0;
    cfg->grid = cfg->family = false;
    int grid_at[BENCH_MAX_SIZES] = {0};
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
    FILE *f = fopen(path, "w");
    if (!f) {
        free(pts);
        return cli_fail(CLI_FAIL, "bench: cannot write %s", path);
    }
    bench_write_summary(f, cfg, &peak, pts, n, &run);
    fclose(f);
    printf("%s: from %d points of %s/bench.csv\n", path, n, dir);
    if (cfg->plots) {
        char msg[256];
        bench_plots(dir, cfg, pts, n, msg, sizeof msg);
        printf("%s/: %s\n", dir, msg);
    }
    free(pts);
    return CLI_OK;
}

int cli_bench(int argc, char **argv)
{
    bench_opts o;
    int rc = parse(argc, argv, &o);
    if (rc != CLI_OK) return rc < 0 ? CLI_OK : rc;
    bench_config *cfg = &o.cfg;
    if (o.from) return from_csv(cfg, o.from);
    if (!make_dir(cfg->out_dir)) return CLI_FAIL;

    nacre_error err = {0};
    nacre_context *ctx = NULL;
    nacre_mesh *mesh = NULL;
    nacre_material *mats[BENCH_MAX_MATERIALS] = {0}, *family[7] = {0};
    bench_setting *plan = NULL;
    bench_point *pts = NULL;
    nacre_image ref = {0}, img = {0};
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
    load_average(run.load_before, sizeof run.load_before);
    double run_start = bench_now_s();

    if (cfg->peak_only) cfg->grid = cfg->family = false, o.list = false;
    for (int i = 0; i < cfg->material_count && cfg->grid; ++i)
        if (nacre_material_load(cfg->materials[i], &mats[i], &err) != NACRE_OK) {
            cli_material_error(&err);
            if (cfg->materials[i] == DEFAULT_MATERIALS[0])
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
    if (n <= 0 || !(pts = calloc((size_t)n, sizeof *pts))) {
        cli_error("bench: nothing to measure (or out of memory)");
        goto done;
    }
    if (o.list) {
        for (int i = 0; i < n; ++i) {
            const bench_setting *s = &plan[i];
            char label[128];
            bench_setting_label(s, s->material >= 0 ? mats[s->material]->name : "family", label, sizeof label);
            printf("%4d %-6s %s%s%s", i + 1, s->group == BENCH_GRID ? "grid" : s->group == BENCH_KNOB ? "knob" : "family",
                   label, s->is_own ? " (own)" : "", s->is_highest ? " (highest)" : "");
            if (s->family_layers) printf(" layers=%d", s->family_layers);
            printf("\n");
        }
        rc = CLI_OK;
        goto done;
    }
    nacre_peak_result peak;
    if (!measure_peak(ctx, cfg, &peak, "peak-before.csv")) goto done;
    bench_print_peak(stderr, &peak);
    char path[1200];

    double total_w = 0;
    for (int i = 0; i < n; ++i) {
        const bench_setting *s = &plan[i];
        total_w += weight_of(s, s->material >= 0 ? mats[s->material] : NULL);
    }
    fprintf(stderr, "nacre: bench: %d points on %s, reference %s; output in %s/\n", n, device, bench_reference_kind(),
            cfg->out_dir);
    bench_progress bar;
    bench_progress_init(&bar, n, total_w);
    int ref_material = -2, ref_layers = -1, ref_size = -1;
    double ref_seconds[BENCH_MAX_MATERIALS + 7] = {0};
    int ref_seconds_size[BENCH_MAX_MATERIALS + 7] = {0};
    for (int i = 0; i < n; ++i) {
        const bench_setting *s = &plan[i];
        bench_point *pt = &pts[i];
        pt->set = *s;
        nacre_material *m = s->material >= 0 ? mats[s->material] : NULL;
        int fi = 0;
        if (!m) {
            while (fi < 6 && family[fi]->layer_count != s->family_layers) ++fi;
            m = family[fi];
        }
        snprintf(pt->material, sizeof pt->material, "%s", m->name);
        pt->layers = m->layer_count;
        char label[128];
        double w = weight_of(s, s->material >= 0 ? m : NULL);
        /* The reference of this material and size, once per run of points that share it. */
        int slot = s->material >= 0 ? s->material : BENCH_MAX_MATERIALS + fi;
        if (s->material != ref_material || s->family_layers != ref_layers || s->size != ref_size) {
            nacre_image_free(&ref);
            snprintf(label, sizeof label, "reference %s %dx%d", m->name, s->size, s->size);
            bench_progress_show(&bar, label, 0, w);
            ref_progress_ctx rp = {&bar, w};
            /* Expected time from the same material at a smaller size: pixels scale it. */
            double estimate = ref_seconds[slot] > 0 ? ref_seconds[slot] * (double)s->size * s->size /
                                                          ((double)ref_seconds_size[slot] * ref_seconds_size[slot])
                                                    : 0;
            bench_ref_info info;
            if (bench_reference(cfg, m, m->name, mesh, s->size, estimate, on_ref_progress, &rp, &ref, &info, &err) !=
                NACRE_OK) {
                bench_progress_end(&bar);
                cli_error("bench: reference of %s at %dx%d: %s", m->name, s->size, s->size, err.message);
                goto done;
            }
            if (!info.cached && !info.skipped) ref_seconds[slot] = info.seconds, ref_seconds_size[slot] = s->size;
            if (info.skipped) ref_seconds[slot] = INFINITY; /* larger sizes: skip too */
            if (run.ref_count < BENCH_MAX_REFS) {
                bench_ref_record *rec = &run.refs[run.ref_count++];
                snprintf(rec->name, sizeof rec->name, "%s", m->name);
                rec->size = s->size, rec->info = info;
            }
            if (!bar.tty && info.skipped && !isfinite(info.seconds))
                fprintf(stderr, "nacre: bench: reference %s %dx%d: skipped, a smaller size was over the budget\n",
                        m->name, s->size, s->size);
            else if (!bar.tty)
                fprintf(stderr, "nacre: bench: reference %s %dx%d: %s %.1f s\n", m->name, s->size, s->size,
                        info.cached ? "cached" : info.skipped ? "skipped, projected over the budget:" : "took",
                        info.seconds);
            ref_material = s->material, ref_layers = s->family_layers, ref_size = s->size;
        }
        bench_setting_label(s, m->name, label, sizeof label);
        bench_progress_show(&bar, label, 0, w);
        nacre_image_free(&img);
        double t_point = bench_now_s();
        if (bench_measure(ctx, m, mesh, s, cfg, pt, &img, &err) != NACRE_OK) {
            snprintf(pt->note, sizeof pt->note, "%.150s", err.message);
            pt->ok = false;
            failed++;
            bench_progress_end(&bar);
            cli_error("bench: %s: %s", label, err.message);
        } else {
            /* The fetch model reads the material as this point rendered it. */
            nacre_lighting l = m->lighting;
            int taps = m->taps, lm = m->lightmap_size;
            m->lighting = s->lighting, m->taps = s->taps;
            if (s->lm_size > 0) m->lightmap_size = s->lm_size;
            derive(pt, m, &img, &ref, mesh);
            m->lighting = l, m->taps = taps, m->lightmap_size = lm;
            pt->ok = true;
            if (!ref.rgba) {
                snprintf(pt->note, sizeof pt->note, "no reference: projected over the %.0f s budget", cfg->ref_budget_s);
            } else if (!isfinite(pt->rmse)) {
                snprintf(pt->note, sizeof pt->note, "no covered pixels to compare");
                pt->ok = false;
                failed++;
            }
        }
        pt->wall_s = bench_now_s() - t_point;
        bench_progress_step(&bar, w);
    }
    bench_progress_end(&bar);
    /* The peak again, after the sweep: the machine's load may have changed. */
    nacre_peak_result peak_after;
    if (!cfg->quick && measure_peak(ctx, cfg, &peak_after, "peak-after.csv")) {
        bench_print_peak(stderr, &peak_after);
        run.peak_before = peak, run.peak_after = peak_after, run.have_after = true;
        best_peak(&peak, &peak_after);
    }
    apply_peak(pts, n, &peak);
    snprintf(path, sizeof path, "%s/peak.csv", cfg->out_dir);
    if (!bench_write_peak_csv(path, &peak)) cli_error("bench: cannot write %s", path);
    bench_mark_pareto(pts, n);

    snprintf(path, sizeof path, "%s/bench.csv", cfg->out_dir);
    if (!bench_write_csv(path, pts, n)) {
        cli_error("bench: cannot write %s", path);
        goto done;
    }
    printf("%s: %d points (%d failed)\n", path, n, failed);
    snprintf(path, sizeof path, "%s/summary.md", cfg->out_dir);
    FILE *f = fopen(path, "w");
    if (!f) {
        cli_error("bench: cannot write %s", path);
        goto done;
    }
    run.wall_s = bench_now_s() - run_start;
    load_average(run.load_after, sizeof run.load_after);
    bench_write_summary(f, cfg, &peak, pts, n, &run);
    fclose(f);
    printf("%s: peaks, fronts, recommended default, layer sweep, targets\n", path);
    if (cfg->plots) {
        char msg[256];
        bench_plots(cfg->out_dir, cfg, pts, n, msg, sizeof msg);
        printf("%s/: %s\n", cfg->out_dir, msg);
    }
    rc = failed ? CLI_FAIL : CLI_OK;
done:
    if (ctx && nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0) {
        cli_error("%u validation error(s)", nacre_context_validation_errors(ctx));
        rc = CLI_FAIL;
    }
    nacre_image_free(&img);
    nacre_image_free(&ref);
    free(pts);
    free(plan);
    free(textures);
    for (int i = 0; i < 7; ++i) nacre_material_destroy(family[i]);
    for (int i = 0; i < BENCH_MAX_MATERIALS; ++i) nacre_material_destroy(mats[i]);
    nacre_mesh_destroy(mesh);
    nacre_context_destroy(ctx);
    return rc;
}
