/* nacre bench: the command line (options, defaults, usage). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_bench.h"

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
            "  --shard K/N           measure only shard K (1..N) of the points: every N-th from the K-th;\n"
            "                        writes DIR/shard.txt beside bench.csv (no fronts or targets yet)\n"
            "  --from DIR1 DIR2 ...  merge the output directories of all N shards of one sweep into\n"
            "                        -o DIR (checked: same plan and options, every shard once), then\n"
            "                        the summary and plots as --from DIR\n"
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
            "  --animate FILE        only the animated case: FILE's first clip played under the materials\n"
            "                        (default materials/heart.json) and the family's 1, 2, 4 and 8 layers\n"
            "                        at --main-size, --frames frames each held still, with the light\n"
            "                        moving and posed: DIR/anim.csv, anim.md, anim_frames.csv and .png\n"
            "  --view YAW,PITCH      camera of the measured view, degrees (default 0,15)\n"
            "  --light YAW,PITCH     directional light, degrees (default 35,40)\n"
            "  --shadows on|off      the light's shadow maps in every point (default on; the heart\n"
            "                        shadows itself, a lone convex mesh casts none: docs/lookdev.md)\n"
            "  --shadows compare     only the shadows' cost: each material's own setting at --main-size\n"
            "                        with shadows off and on, a steady frame and a light change:\n"
            "                        DIR/shadows.csv and shadows.md\n"
            "  --env compare         only the environment's and shadows' cost: each material's own\n"
            "                        setting at --main-size without both (today's light) and with both,\n"
            "                        a steady frame, a light change and an environment change (its\n"
            "                        rotation): DIR/env.csv and env.md\n"
            "  --env-map FILE        its HDRI (default " BENCH_ENV_DEFAULT "),\n"
            "                        with --env-intensity X and --env-rotation DEG as nacre render's\n"
            "  --ref-tolerance T     reference disc-integral tolerance (default 1e-3)\n"
            "  --ref-lightmap-size N reference light-map size; 0: nacre ref's own default (default: 512,\n"
            "                        or 8192 / layers if smaller, at least 256; --quick 128)\n"
            "  --ref-budget S        skip a reference projected to take over S seconds; its points get\n"
            "                        no error values (default 600; 0: no limit)\n"
            "  --peak-size N         fetch probe size in pixels per side (default 512; --quick 128)\n"
            "  --phys                also the error against the physical reference (nacre phys: Blender's\n"
            "                        Cycles on the scene the material stands for, docs/physics.md), one\n"
            "                        per sample material and size, cached in DIR/phys/; the summary splits\n"
            "                        the error into the model's and the discretization's. Curved\n"
            "                        meshes down to their fold limit (docs/physics.md 1); needs Blender\n"
            "  --phys-medium S,A[,G] a medium between the sheets: scattering, absorption per mm (each a number\n"
            "                        or R/G/B), anisotropy; media top down as M1@T1;M2 (as nacre phys)\n"
            "                        (default none: vacuum)\n"
            "  --phys-tolerance T    stop doubling Cycles' samples at an RMS change under T (default 0.004)\n"
            "  --phys-max-samples N  Cycles' samples at most (default 1024)\n"
            "  --blender FILE        the Blender executable (default $NACRE_BLENDER, else blender on PATH)\n"
            "  --device SUBSTRING    pick the Vulkan device by name (also NACRE_DEVICE)\n"
            "  --validate            Khronos validation; any error fails the run (also NACRE_VALIDATE=1)\n");
}

static const char *const DEFAULT_MATERIALS[] = {"materials/heart.json", "materials/skin.json", "materials/alien.json",
                                                "materials/jelly.json", "materials/deep32.json"};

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

int cli_bench_parse(int argc, char **argv, bench_opts *o)
{
    memset(o, 0, sizeof *o);
    bench_config *c = &o->cfg;
    c->out_dir = "bench-out";
    c->mesh = "heart";
    c->frames = 10, c->warmup = 2, c->moving_frames = -1;
    c->family = c->grid = c->plots = true;
    c->main_size = 256;
    c->view = (bench_view){0, 15, 35, 40, NACRE_SHADOWS_DEFAULT, NULL};
    c->ref_tolerance = -1, c->ref_lightmap_size = -2, c->ref_budget_s = 600;
    o->env = (cli_env){.path = BENCH_ENV_DEFAULT, .intensity = 1};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        static const char *const flags[] = {"--quick", "--peak", "--no-family", "--no-grid", "--no-plots", "--validate",
                                            "--list", "--phys"};
        bool flag = false;
        for (size_t k = 0; k < sizeof flags / sizeof flags[0]; ++k) flag |= !strcmp(a, flags[k]);
        if (flag) {
            if (!strcmp(a, "--quick")) c->quick = true;
            else if (!strcmp(a, "--peak")) c->peak_only = true;
            else if (!strcmp(a, "--no-family")) c->family = false;
            else if (!strcmp(a, "--no-grid")) c->grid = false;
            else if (!strcmp(a, "--no-plots")) c->plots = false;
            else if (!strcmp(a, "--list")) o->list = true;
            else if (!strcmp(a, "--phys")) c->phys = true;
            else o->validate = true;
            continue;
        }
        if (!strcmp(a, "--env-intensity") || !strcmp(a, "--env-rotation")) {
            int taken = cli_env_option("bench", argc, argv, &i, &o->env);
            if (taken != 1) return taken;
            o->env_given = true;
            continue;
        }
        if (a[0] != '-') {
            return cli_fail(CLI_USAGE, "bench: unexpected argument \"%s\" (materials go in --materials A,B)", a);
        }
        if (i + 1 >= argc) {
            return cli_fail(CLI_USAGE, "bench: %s needs a value", a);
        }
        const char *v = argv[++i];
        float f2[2];
        if (!strcmp(a, "-o") || !strcmp(a, "--out")) c->out_dir = v, o->out_given = true;
        else if (!strcmp(a, "--materials")) {
            if (strlen(v) >= sizeof o->materials_buf) {
                return cli_fail(CLI_USAGE, "bench: --materials list too long");
            }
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
                return cli_fail(CLI_USAGE, "bench: --sizes wants up to %d sizes from 16 to 4096, like 256,512, got \"%s\"", BENCH_MAX_SIZES, v);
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
        else if (!strcmp(a, "--from")) {
            /* The directories up to the next option. */
            for (--i; i + 1 < argc && argv[i + 1][0] != '-'; ++i) {
                if (o->from_count == CLI_BENCH_MAX_FROM) {
                    return cli_fail(CLI_USAGE, "bench: --from takes at most %d directories", CLI_BENCH_MAX_FROM);
                }
                o->from[o->from_count++] = argv[i + 1];
            }
            if (!o->from_count) return cli_fail(CLI_USAGE, "bench: --from needs a directory");
        } else if (!strcmp(a, "--shard")) {
            char extra;
            if (sscanf(v, "%d/%d%c", &c->shard, &c->shard_count, &extra) != 2 || c->shard_count < 1 ||
                c->shard_count > 100000 || c->shard < 1 || c->shard > c->shard_count) {
                return cli_fail(CLI_USAGE, "bench: --shard wants K/N with 1 <= K <= N (like 2/4), got \"%s\"", v);
            }
        }
        else if (!strcmp(a, "--mesh")) c->mesh = v;
        else if (!strcmp(a, "--animate")) o->animate = v;
        else if (!strcmp(a, "--shadows")) {
            if (!strcmp(v, "on")) c->view.shadows = NACRE_SHADOWS_ON;
            else if (!strcmp(v, "off")) c->view.shadows = NACRE_SHADOWS_OFF;
            else if (!strcmp(v, "compare")) o->shadow_cost = true;
            else return cli_fail(CLI_USAGE, "bench: --shadows wants on, off or compare, got \"%s\"", v);
        }
        else if (!strcmp(a, "--env")) {
            if (strcmp(v, "compare"))
                return cli_fail(CLI_USAGE, "bench: --env wants compare (the HDRI goes in --env-map FILE), got \"%s\"", v);
            o->env_cost = true;
        } else if (!strcmp(a, "--env-map")) o->env.path = v, o->env_given = true;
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
        } else if (!strcmp(a, "--phys-medium")) {
            if (!phys_medium_parse(v, &c->phys_medium)) {
                return cli_fail(CLI_USAGE, "bench: --phys-medium wants " PHYS_MEDIUM_SYNTAX ", got \"%s\"", v);
            }
            o->phys_given = true;
        } else if (!strcmp(a, "--phys-tolerance")) {
            float t;
            if (cli_parse_floats(v, &t, 1) != 1 || !(t > 0) || t > 1) {
                return cli_fail(CLI_USAGE, "bench: --phys-tolerance wants a number in (0, 1], got \"%s\"", v);
            }
            c->phys_tolerance = t, o->phys_given = true;
        } else if (!strcmp(a, "--phys-max-samples")) {
            if (!cli_parse_int(v, 1, 1 << 20, &c->phys_max_samples)) {
                return cli_fail(CLI_USAGE, "bench: --phys-max-samples wants 1..%d, got \"%s\"", 1 << 20, v);
            }
            o->phys_given = true;
        } else if (!strcmp(a, "--blender")) c->blender = v, o->phys_given = true;
        else if (!strcmp(a, "--device")) o->device = v;
        else {
            return cli_fail(CLI_USAGE, "bench: unknown option \"%s\" (try nacre bench --help)", a);
        }
    }
    if (c->shard_count && (o->from_count || c->peak_only)) {
        return cli_fail(CLI_USAGE, "bench: --shard measures a share of the sweep: not with %s",
                        o->from_count ? "--from" : "--peak");
    }
    if (o->env_given && !o->env_cost) {
        return cli_fail(CLI_USAGE, "bench: --env-map, --env-intensity and --env-rotation go with --env compare");
    }
    if (o->env_cost && o->shadow_cost) {
        return cli_fail(CLI_USAGE, "bench: --env compare measures shadows too: not with --shadows compare");
    }
    if (o->phys_given && !c->phys) {
        return cli_fail(CLI_USAGE, "bench: --phys-medium, --phys-tolerance, --phys-max-samples and --blender go with --phys");
    }
    if (c->phys && (o->from_count || c->peak_only || !c->grid)) {
        return cli_fail(CLI_USAGE, "bench: --phys measures the sample materials: not with %s",
                        o->from_count ? "--from (the CSV keeps the phys columns)" : c->peak_only ? "--peak" : "--no-grid");
    }
    if (!c->material_count) {
        c->material_count = (int)(sizeof DEFAULT_MATERIALS / sizeof DEFAULT_MATERIALS[0]);
        for (int i = 0; i < c->material_count; ++i) c->materials[i] = DEFAULT_MATERIALS[i];
        o->materials_default = true;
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
    if (!c->phys_tolerance) c->phys_tolerance = 0.004;
    if (!c->phys_max_samples) c->phys_max_samples = 1024;
    return CLI_OK;
}
