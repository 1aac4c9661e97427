/* nacre bench --shadows compare: what the shadow maps cost. Each material's own setting at
 * --main-size on the bench's mesh with the light's shadows off and on, alternately, three times
 * each (cli_bench_compare.c): the steady frame (fixed light, moving camera: the maps are rendered
 * once) and the frame with the light moving (maps and light maps every frame). DIR/shadows.csv
 * and DIR/shadows.md, with the ratios against the 1.5x target. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_bench.h"

static bool write_outputs(const bench_config *cfg, const bench_point *off, const bench_point *on, int n,
                          const char *device)
{
    FILE *f = cli_bench_open(cfg, "shadows.csv");
    if (!f) return false;
    fprintf(f, "material,size,frames,steady_off_ms,steady_on_ms,steady_ratio,moving_off_ms,moving_on_ms,moving_ratio\n");
    for (int i = 0; i < n; ++i)
        fprintf(f, "%s,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", off[i].material, off[i].set.size, off[i].frames,
                off[i].frame_ms, on[i].frame_ms, on[i].frame_ms / off[i].frame_ms, off[i].moving_frame_ms,
                on[i].moving_frame_ms, on[i].moving_frame_ms / off[i].moving_frame_ms);
    bool ok = fclose(f) == 0;
    if (!(f = cli_bench_open(cfg, "shadows.md"))) return false;
    fprintf(f, "# Shadows' cost: %s on %s\n\nGPU ms per frame (medians of %d timed frames and of %d with the light moving; "
               "the median of %d such measurements, off and on alternately, in one run) at %dx%d, each material's own "
               "setting. Target: within 1.5x.\n\n"
               "| material | steady off | steady on | ratio | light moving off | light moving on | ratio | target |\n"
               "|---|---:|---:|---:|---:|---:|---:|---|\n",
            cfg->mesh, device, cfg->frames, cfg->moving_frames, BENCH_COMPARE_REPEATS, cfg->main_size, cfg->main_size);
    for (int i = 0; i < n; ++i) {
        double rs = on[i].frame_ms / off[i].frame_ms, rm = on[i].moving_frame_ms / off[i].moving_frame_ms;
        bool moving = off[i].moving_frames > 0;
        fprintf(f, "| %s | %.2f | %.2f | %.2fx | ", off[i].material, off[i].frame_ms, on[i].frame_ms, rs);
        if (moving) fprintf(f, "%.2f | %.2f | %.2fx | ", off[i].moving_frame_ms, on[i].moving_frame_ms, rm);
        else fprintf(f, "- | - | - | ");
        fprintf(f, "%s |\n", rs <= 1.5 && (!moving || rm <= 1.5) ? "met" : "missed");
    }
    return fclose(f) == 0 && ok;
}

static void print_row(const bench_point *pts, int i, int nc)
{
    (void)nc;
    const bench_point *off = &pts[i], *on = &pts[BENCH_MAX_MATERIALS + i];
    if (i == 0)
        printf("%-10s %10s %10s %7s %11s %11s %7s\n", "material", "steady off", "steady on", "ratio", "moving off",
               "moving on", "ratio");
    printf("%-10s %10.2f %10.2f %6.2fx %11.2f %11.2f %6.2fx\n", off->material, off->frame_ms, on->frame_ms,
           on->frame_ms / off->frame_ms, off->moving_frame_ms, on->moving_frame_ms,
           on->moving_frame_ms / off->moving_frame_ms);
}

int cli_bench_shadows(bench_opts *o)
{
    bench_point *pts = calloc(2 * BENCH_MAX_MATERIALS, sizeof *pts);
    if (!pts) return cli_fail(CLI_FAIL, "bench: out of memory");
    const bench_case cases[2] = {{.shadows = NACRE_SHADOWS_OFF}, {.shadows = NACRE_SHADOWS_ON}};
    char device[256];
    int rc = cli_bench_compare(o, "shadows' cost", cases, 2, pts, device, sizeof device, print_row);
    if (rc == CLI_OK && !write_outputs(&o->cfg, pts, pts + BENCH_MAX_MATERIALS, o->cfg.material_count, device))
        rc = CLI_FAIL;
    if (rc == CLI_OK) printf("wrote %s/shadows.csv, shadows.md\n", o->cfg.out_dir);
    free(pts);
    return rc;
}
