/* sweep.c - nacre bench's sweep (bench.h): each point of the plan in order (its reference once
 * per material and size, the physical one with --phys, the GPU frames and the metrics) on a
 * progress bar, and the peak's shares once the peak is known. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "nacre/util.h"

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

/* --phys: a line per round of Cycles' doubling (a reference takes a while). */
typedef struct phys_progress_ctx {
    bench_progress *bar;
    const char *name;
    int size;
    double tolerance;
} phys_progress_ctx;

static void on_phys_progress(void *user, int samples, double change, double seconds)
{
    phys_progress_ctx *p = user;
    if (p->bar->tty) fprintf(stderr, "\r\033[K");
    fprintf(stderr, "nacre: bench: physical reference %s %dx%d: %d samples, change %.3g (tolerance %.3g), %.1f s\n",
            p->name, p->size, p->size, samples, change, p->tolerance, seconds);
}

/* The physical reference of m at size (--phys) and nacre ref's error against it (the model
 * error); false after a message. */
static bool phys_reference_of(const bench_config *cfg, nacre_material *m, const nacre_mesh *mesh, int size,
                              const nacre_image *ref, bench_progress *bar, nacre_image *phys, bench_error *model,
                              bench_run_info *run)
{
    nacre_error err = {0};
    phys_progress_ctx pp = {bar, m->name, size, cfg->phys_tolerance};
    bench_phys_info info;
    if (bar->tty) fprintf(stderr, "\r\033[K");
    fprintf(stderr, "nacre: bench: physical reference %s %dx%d (Cycles, up to %d samples)\n", m->name, size, size,
            cfg->phys_max_samples);
    if (bench_phys_reference(cfg, m, mesh, size, on_phys_progress, &pp, phys, &info, &err) != NACRE_OK) {
        bench_progress_end(bar);
        bench_say("bench: physical reference of %s at %dx%d: %s", m->name, size, size, err.message);
        return false;
    }
    *model = (bench_error){.rmse = NAN, .psnr_db = NAN, .ssim = NAN, .max_abs = NAN};
    if (ref->rgba) bench_compare(ref, phys, model);
    fprintf(stderr, "nacre: bench: physical reference %s %dx%d: %s, %d samples, change %.3g%s, %.1f s; nacre ref "
                    "against it: RMSE %.4f (%.1f dB)\n",
            m->name, size, size, info.cached ? "cached" : "rendered", info.samples, info.change,
            info.change < cfg->phys_tolerance ? "" : " (NOT converged: --phys-max-samples)", info.seconds, model->rmse,
            model->psnr_db);
    if (run->phys_count < BENCH_MAX_REFS) {
        bench_phys_record *rec = &run->phys[run->phys_count++];
        snprintf(rec->name, sizeof rec->name, "%s", m->name);
        rec->size = size, rec->info = info;
    }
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
    bench_fetches pf = bench_propagate_fetches(m_used, !mesh->uv_density_uniform, mesh->uv_density_mean);
    pt->propagate_fetches8 = pf.rgba8, pt->propagate_fetches16 = pf.rgba16f;
}

void bench_apply_peak(bench_point *pts, int n, const nacre_peak_result *peak)
{
    for (int i = 0; i < n; ++i) {
        bench_point *pt = &pts[i];
        bench_fetches cf = {pt->fetch8_pp, pt->fetch16_pp}, pf = {pt->propagate_fetches8, pt->propagate_fetches16};
        double p8 = bench_peak_rate(peak, pt->set.path, NACRE_PEAK_RGBA8_SRGB);
        double p16 = bench_peak_rate(peak, pt->set.path, NACRE_PEAK_RGBA16F);
        pt->composite_fetch_min_ms = bench_fetch_ms(cf, pt->covered_pixels, p8, p16);
        pt->composite_share = pt->composite_ms > 0 ? pt->composite_fetch_min_ms / pt->composite_ms : NAN;
        /* Propagation is a compute pass whatever the shading path. */
        pt->propagate_fetch_min_ms = bench_fetch_ms(pf, 1, bench_peak_best(peak, NACRE_PEAK_COMPUTE, NACRE_PEAK_RGBA8_SRGB),
                                                    bench_peak_best(peak, NACRE_PEAK_COMPUTE, NACRE_PEAK_RGBA16F));
        pt->propagate_share = pt->propagate_ms > 0 ? pt->propagate_fetch_min_ms / pt->propagate_ms : NAN;
    }
}

/* The interrupt line (nacre_interrupt_set_kept): references are cached as each finishes,
 * points only at the end. */
static void set_kept(const bench_config *cfg, const bench_run_info *run, int done, int total)
{
    int refs = 0;
    for (int k = 0; k < run->ref_count; ++k) refs += !run->refs[k].info.skipped;
    char kept[4400];
    snprintf(kept, sizeof kept,
             "%d reference%s in %s/ref/ (reused by a rerun with the same settings); not the %d of %d points "
             "measured (the tables are written at the end)",
             refs, refs == 1 ? "" : "s", cfg->out_dir, done, total);
    nacre_interrupt_set_kept(kept);
}

bool bench_sweep(nacre_context *ctx, const bench_config *cfg, const bench_setting *plan, int n,
                 nacre_material *const *mats, nacre_material *const *family, const nacre_mesh *mesh, const char *device,
                 int plan_total, bench_point *pts, bench_run_info *run, int *failed)
{
    nacre_error err = {0};
    nacre_image ref = {0}, img = {0}, phys = {0};
    bench_error model = {.rmse = NAN, .psnr_db = NAN, .ssim = NAN, .max_abs = NAN};
    bool ok = false;
    double total_w = 0;
    for (int i = 0; i < n; ++i) {
        const bench_setting *s = &plan[i];
        total_w += weight_of(s, s->material >= 0 ? mats[s->material] : NULL);
    }
    if (cfg->shard_count)
        fprintf(stderr, "nacre: bench: shard %d/%d: %d of the plan's %d points\n", cfg->shard, cfg->shard_count, n,
                plan_total);
    fprintf(stderr, "nacre: bench: %d points on %s, reference %s; output in %s/\n", n, device, bench_reference_kind(),
            cfg->out_dir);
    bench_progress bar;
    bench_progress_init(&bar, n, total_w);
    set_kept(cfg, run, 0, n);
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
        pt->phys_rmse = pt->phys_psnr_db = pt->model_rmse = pt->model_psnr_db = NAN;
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
                bench_say("bench: reference of %s at %dx%d: %s", m->name, s->size, s->size, err.message);
                goto fail;
            }
            if (!info.cached && !info.skipped) ref_seconds[slot] = info.seconds, ref_seconds_size[slot] = s->size;
            if (info.skipped) ref_seconds[slot] = INFINITY; /* larger sizes: skip too */
            if (run->ref_count < BENCH_MAX_REFS) {
                bench_ref_record *rec = &run->refs[run->ref_count++];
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
            /* The family is generated (no file for the physical scene's key): the grid only. */
            nacre_image_free(&phys);
            if (cfg->phys && s->material >= 0 &&
                !phys_reference_of(cfg, m, mesh, s->size, &ref, &bar, &phys, &model, run))
                goto fail;
        }
        bench_setting_label(s, m->name, label, sizeof label);
        bench_progress_show(&bar, label, 0, w);
        nacre_image_free(&img);
        double t_point = bench_now_s();
        if (bench_measure(ctx, m, mesh, s, cfg, pt, &img, &err) != NACRE_OK) {
            snprintf(pt->note, sizeof pt->note, "%.150s", err.message);
            pt->ok = false;
            (*failed)++;
            bench_progress_end(&bar);
            bench_say("bench: %s: %s", label, err.message);
        } else {
            /* The fetch model reads the material as this point rendered it. */
            nacre_lighting l = m->lighting;
            int taps = m->taps, lm = m->lightmap_size;
            nacre_base_blur bb = m->base_blur;
            m->lighting = s->lighting, m->taps = s->taps, m->base_blur = s->base_blur;
            if (s->lm_size > 0) m->lightmap_size = s->lm_size;
            derive(pt, m, &img, &ref, mesh);
            m->lighting = l, m->taps = taps, m->lightmap_size = lm, m->base_blur = bb;
            if (phys.rgba) {
                bench_error e;
                bench_compare(&img, &phys, &e);
                pt->phys_rmse = e.rmse, pt->phys_psnr_db = e.psnr_db;
                pt->model_rmse = model.rmse, pt->model_psnr_db = model.psnr_db;
            }
            pt->ok = true;
            if (!ref.rgba) {
                snprintf(pt->note, sizeof pt->note, "no reference: projected over the %.0f s budget", cfg->ref_budget_s);
            } else if (!isfinite(pt->rmse)) {
                snprintf(pt->note, sizeof pt->note, "no covered pixels to compare");
                pt->ok = false;
                (*failed)++;
            }
        }
        pt->wall_s = bench_now_s() - t_point;
        bench_progress_step(&bar, w);
        set_kept(cfg, run, i + 1, n);
    }
    bench_progress_end(&bar);
    ok = true;
fail:
    nacre_image_free(&img);
    nacre_image_free(&ref);
    nacre_image_free(&phys);
    return ok;
}
