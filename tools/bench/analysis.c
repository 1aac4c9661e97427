/* What the sweep means: Pareto fronts of error against time, the recommended default, the
 * layer-count sweep against its fetch-bound minimum, and the targets of docs/performance.md,
 * each reported as measured (met, or missed by how much). Written as Markdown. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

static bool usable(const bench_point *p) { return p->ok && isfinite(p->frame_ms) && isfinite(p->rmse); }

void bench_mark_pareto(bench_point *pts, int n)
{
    /* Per material and size, over the grid: no other point is at most as slow and at most as
     * wrong while strictly better in one. */
    for (int i = 0; i < n; ++i) {
        bench_point *p = &pts[i];
        p->pareto = false;
        if (p->set.group != BENCH_GRID || !usable(p)) continue;
        bool dominated = false;
        for (int j = 0; j < n && !dominated; ++j) {
            const bench_point *q = &pts[j];
            if (j == i || q->set.group != BENCH_GRID || !usable(q) || q->set.material != p->set.material ||
                q->set.size != p->set.size)
                continue;
            if (q->frame_ms <= p->frame_ms && q->rmse <= p->rmse && (q->frame_ms < p->frame_ms || q->rmse < p->rmse))
                dominated = true;
        }
        p->pareto = !dominated;
    }
}

static void setting_text(const bench_setting *s, char *buf, size_t len)
{
    char lm[32] = "";
    if (s->lighting == NACRE_LIGHTING_LIGHTMAP)
        snprintf(lm, sizeof lm, ", lm %d%s", s->lm_size, s->precision == NACRE_LIGHTMAP_FLOAT ? " f32" : "");
    snprintf(buf, len, "%s, %d taps%s%s", nacre_lighting_name(s->lighting), s->taps, lm,
             s->base_blur == NACRE_BASE_BLUR_PYRAMID ? ", pyramid" : "");
}

static const bench_point *find(const bench_point *pts, int n, int material, int size, bool (*pred)(const bench_point *))
{
    for (int i = 0; i < n; ++i)
        if (pts[i].set.material == material && pts[i].set.size == size && pts[i].set.group == BENCH_GRID &&
            usable(&pts[i]) && pred(&pts[i]))
            return &pts[i];
    return NULL;
}
static bool is_highest(const bench_point *p) { return p->set.is_highest; }
static bool is_own(const bench_point *p) { return p->set.is_own; }

static const char *met(bool ok) { return ok ? "**met**" : "**missed**"; }

/* A grid setting (mode, taps, light-map size) measured on every material at `size`. */
typedef struct candidate {
    bench_setting s;
    double worst_loss_db, mean_ratio, limit_db;
    int found;
} candidate;

static bool same_knobs(const bench_setting *a, const bench_setting *b)
{
    return a->lighting == b->lighting && a->taps == b->taps && a->lm_size == b->lm_size && a->precision == b->precision &&
           a->path == b->path && a->base_blur == b->base_blur;
}

/* The grid point of material `mi` at `size` with the knobs of `s`. */
static const bench_point *find_setting(const bench_point *pts, int n, int mi, int size, const bench_setting *s)
{
    for (int i = 0; i < n; ++i)
        if (pts[i].set.group == BENCH_GRID && pts[i].set.material == mi && pts[i].set.size == size &&
            usable(&pts[i]) && same_knobs(&pts[i].set, s))
            return &pts[i];
    return NULL;
}

static void recommend(const bench_config *cfg, const bench_point *pts, int n, int size, double limit_db, candidate *best)
{
    candidate c[256];
    int nc = 0;
    for (int i = 0; i < n && nc < 256; ++i) {
        const bench_point *p = &pts[i];
        if (p->set.group != BENCH_GRID || p->set.size != size || !usable(p)) continue;
        int k;
        for (k = 0; k < nc; ++k)
            if (same_knobs(&c[k].s, &p->set)) break;
        if (k == nc) c[nc++] = (candidate){.s = p->set};
    }
    /* Judged over the materials whose highest setting has an error (a skipped reference leaves
     * a material out; the summary names it). */
    int with_ref = 0;
    for (int mi = 0; mi < cfg->material_count; ++mi) with_ref += find(pts, n, mi, size, is_highest) != NULL;
    int pick = -1;
    for (int k = 0; k < nc; ++k) {
        double worst = -1e9, ratio = 0;
        int found = 0;
        for (int mi = 0; mi < cfg->material_count; ++mi) {
            const bench_point *hi = find(pts, n, mi, size, is_highest);
            for (int i = 0; i < n && hi; ++i) {
                const bench_point *p = &pts[i];
                if (p->set.group != BENCH_GRID || p->set.material != mi || p->set.size != size || !usable(p) ||
                    !same_knobs(&p->set, &c[k].s))
                    continue;
                double loss = hi->psnr_db - p->psnr_db;
                if (loss > worst) worst = loss;
                ratio += p->frame_ms / hi->frame_ms;
                found++;
                break;
            }
        }
        c[k].worst_loss_db = worst, c[k].mean_ratio = found ? ratio / found : INFINITY, c[k].found = found;
        if (found < with_ref || found == 0) continue;
        bool ok_k = worst <= limit_db, ok_p = pick >= 0 && c[pick].worst_loss_db <= limit_db;
        if (pick < 0 || (ok_k && !ok_p) || (ok_k && ok_p && c[k].mean_ratio < c[pick].mean_ratio) ||
            (!ok_k && !ok_p && worst < c[pick].worst_loss_db))
            pick = k;
    }
    if (pick >= 0) *best = c[pick];
    else best->found = 0;
    best->limit_db = limit_db;
}

static void materials_section(FILE *f, const bench_config *cfg, const bench_point *pts, int n, const char *const *names,
                              int size, candidate best[2])
{
    fprintf(f, "\n## Sample materials at %dx%d\n\n", size, size);
    fprintf(f, "Frame = steady frame with a fixed light (the composite; light maps are not recomputed). "
               "Errors against the reference of the same view.\n\n");
    fprintf(f, "| material | setting | frame ms | PSNR dB | loss vs highest dB | SSIM | RMSE | light moving ms |\n"
               "|---|---|---:|---:|---:|---:|---:|---:|\n");
    for (int mi = 0; mi < cfg->material_count; ++mi) {
        const bench_point *hi = find(pts, n, mi, size, is_highest), *own = find(pts, n, mi, size, is_own);
        const bench_point *rows[2] = {hi, own};
        const char *what[2] = {"highest", "own file"};
        for (int r = 0; r < 2; ++r) {
            if (!rows[r]) continue;
            char st[96];
            setting_text(&rows[r]->set, st, sizeof st);
            fprintf(f, "| %s | %s: %s | %.2f | %.2f | %.2f | %.4f | %.5f | %.2f |\n", names[mi], what[r], st,
                    rows[r]->frame_ms, rows[r]->psnr_db, hi ? hi->psnr_db - rows[r]->psnr_db : NAN, rows[r]->ssim,
                    rows[r]->rmse, rows[r]->moving_frame_ms);
        }
    }
    fprintf(f, "\n### Pareto fronts (frame ms against RMSE)\n\n");
    for (int mi = 0; mi < cfg->material_count; ++mi) {
        fprintf(f, "- **%s**:", names[mi]);
        /* Fronts listed fastest first. */
        double last = -1;
        for (;;) {
            const bench_point *next = NULL;
            for (int i = 0; i < n; ++i)
                if (pts[i].pareto && pts[i].set.material == mi && pts[i].set.size == size && pts[i].frame_ms > last &&
                    (!next || pts[i].frame_ms < next->frame_ms))
                    next = &pts[i];
            if (!next) break;
            char st[96];
            setting_text(&next->set, st, sizeof st);
            fprintf(f, " %s (%.1f ms, %.1f dB);", st, next->frame_ms, next->psnr_db);
            last = next->frame_ms;
        }
        fprintf(f, "\n");
    }

    /* Two recommendations: the setting within 1 dB of the highest on every material at the
     * lowest mean cost relative to the highest (if none is, the one losing least), and the same
     * within 3 dB. */
    recommend(cfg, pts, n, size, 1.0, &best[0]);
    recommend(cfg, pts, n, size, 3.0, &best[1]);
}

static void recommendation_table(FILE *f, const bench_config *cfg, const bench_point *pts, int n,
                                 const char *const *names, int size, const candidate *rec)
{
    char st[96];
    setting_text(&rec->s, st, sizeof st);
    if (rec->limit_db <= 1.0)
        fprintf(f, "\n### Recommended default at %dx%d (within %.0f dB): %s\n\n", size, size, rec->limit_db, st);
    else
        fprintf(f, "\n### Cheapest within %.0f dB at %dx%d: %s\n\n", rec->limit_db, size, size, st);
    fprintf(f, "At most %.2f dB from the highest setting on every material (worst case), at %.0f%% of its frame time on "
               "average%s.\n\n",
            rec->worst_loss_db, 100 * rec->mean_ratio,
            rec->worst_loss_db <= rec->limit_db ? "" : " (no setting of the grid is within the limit everywhere)");
    for (int mi = 0; mi < cfg->material_count; ++mi)
        if (!find(pts, n, mi, size, is_highest))
            fprintf(f, "%s is left out: it has no error values at this size (its reference was skipped).\n\n", names[mi]);
    fprintf(f, "| material | frame ms | light moving ms | PSNR dB | loss vs highest dB | SSIM | memory MiB |\n"
               "|---|---:|---:|---:|---:|---:|---:|\n");
    for (int mi = 0; mi < cfg->material_count; ++mi) {
        const bench_point *hi = find(pts, n, mi, size, is_highest);
        const bench_point *p = hi ? find_setting(pts, n, mi, size, &rec->s) : NULL;
        if (p)
            fprintf(f, "| %s | %.2f | %.2f | %.2f | %.2f | %.4f | %.1f |\n", names[mi], p->frame_ms, p->moving_frame_ms,
                    p->psnr_db, hi->psnr_db - p->psnr_db, p->ssim,
                    (double)(p->target_bytes + p->texture_bytes) / 1048576.0);
    }
}

static void targets_quality(FILE *f, const bench_config *cfg, const bench_point *pts, int n, const char *const *names,
                            int size, const candidate rec[2])
{
    char st[96], builtin_text[96];
    bool main = size == cfg->main_size;
    /* The built-in default: what a material file that names no quality gets, on the device's
     * automatic path with half-float light maps (the grid's own knobs). */
    bench_setting builtin = {.group = BENCH_GRID, .size = size, .path = cfg->auto_path,
                             .precision = NACRE_LIGHTMAP_HALF};
    nacre_material *dm = nacre_material_create_default(2);
    if (dm) {
        builtin.lighting = dm->lighting, builtin.taps = dm->taps, builtin.lm_size = dm->lightmap_size;
        builtin.base_blur = dm->base_blur;
        nacre_material_destroy(dm);
    }
    setting_text(&builtin, builtin_text, sizeof builtin_text);
    for (int r = 0; r < 2 && main; ++r)
        if (rec[r].found) recommendation_table(f, cfg, pts, n, names, size, &rec[r]);
    fprintf(f, "\n### Quality targets at %dx%d%s\n\n", size, size,
            main ? "" : " (reduced grid: own settings against the highest only)");
    for (int mi = 0; mi < cfg->material_count; ++mi) {
        const bench_point *hi = find(pts, n, mi, size, is_highest), *own = find(pts, n, mi, size, is_own);
        if (!hi) {
            fprintf(f, "- %s: not judged: no error values at this size (its reference was skipped).\n", names[mi]);
            continue;
        }
        if (own)
            fprintf(f, "- %s: its own settings are %.2f dB from the highest (target <= 1 dB): %s.\n", names[mi],
                    hi->psnr_db - own->psnr_db, met(hi->psnr_db - own->psnr_db <= 1.0));
        if (!main) continue;
        const bench_point *def = find_setting(pts, n, mi, size, &builtin);
        if (def)
            fprintf(f, "- %s: the built-in default (%s) is %.2f dB from the highest (target <= 1 dB): %s.\n", names[mi],
                    builtin_text, hi->psnr_db - def->psnr_db, met(hi->psnr_db - def->psnr_db <= 1.0));
        const bench_point *rp = rec[0].found ? find_setting(pts, n, mi, size, &rec[0].s) : NULL;
        if (rp)
            fprintf(f, "- %s: the recommended default is %.2f dB from the highest (target <= 1 dB): %s.\n", names[mi],
                    hi->psnr_db - rp->psnr_db, met(hi->psnr_db - rp->psnr_db <= 1.0));
        /* Cheapest setting with under 3 dB loss, and whether it is 10x cheaper. */
        const bench_point *cheap = NULL;
        for (int i = 0; i < n; ++i) {
            const bench_point *p = &pts[i];
            if (p->set.group == BENCH_GRID && p->set.material == mi && p->set.size == size && usable(p) &&
                hi->psnr_db - p->psnr_db < 3.0 && (!cheap || p->frame_ms < cheap->frame_ms))
                cheap = p;
        }
        if (cheap) {
            setting_text(&cheap->set, st, sizeof st);
            double x = hi->frame_ms / cheap->frame_ms;
            fprintf(f, "- %s: cheapest setting under 3 dB loss is %s, %.2f dB loss, %.1fx cheaper than the highest "
                       "(%.2f vs %.2f ms; target >= 10x): %s.\n",
                    names[mi], st, hi->psnr_db - cheap->psnr_db, x, cheap->frame_ms, hi->frame_ms, met(x >= 10));
        }
    }
}

/* --phys: the error split in two per material, the model's (nacre ref against the physical
 * reference) and the discretization's (a setting against nacre ref), beside the setting's error
 * against the physical reference, which holds both. */
static void physics_section(FILE *f, const bench_config *cfg, const bench_point *pts, int n, const char *const *names,
                            int size)
{
    bool any = false;
    for (int i = 0; i < n && !any; ++i) any = pts[i].set.size == size && isfinite(pts[i].phys_rmse);
    if (!any) return;
    fprintf(f, "\n### Model error and discretization error at %dx%d\n\n"
               "Against the physical reference (Cycles on the scene the material stands for, docs/physics.md) of the "
               "same view, light and size. Model error: nacre ref (the model, converged) against it. A setting's "
               "error against ref is its discretization error; against physics, both together.\n\n",
            size, size);
    for (int mi = 0; mi < cfg->material_count; ++mi) {
        const bench_point *hi = find(pts, n, mi, size, is_highest), *own = find(pts, n, mi, size, is_own);
        const bench_point *any_pt = NULL;
        for (int i = 0; i < n && !any_pt; ++i)
            if (pts[i].set.group == BENCH_GRID && pts[i].set.material == mi && pts[i].set.size == size &&
                isfinite(pts[i].phys_rmse))
                any_pt = &pts[i];
        if (!any_pt) {
            fprintf(f, "- %s: no physical reference at this size.\n", names[mi]);
            continue;
        }
        if (!isfinite(any_pt->model_rmse)) {
            fprintf(f, "- %s: no model error: its nacre ref at this size was skipped.\n", names[mi]);
            continue;
        }
        fprintf(f, "- %s: model error %.4f RMSE (%.1f dB)", names[mi], any_pt->model_rmse, any_pt->model_psnr_db);
        if (own) fprintf(f, "; own setting %.4f against ref, %.4f against physics", own->rmse, own->phys_rmse);
        if (hi) fprintf(f, "; highest %.4f against ref, %.4f against physics", hi->rmse, hi->phys_rmse);
        fprintf(f, ".\n");
    }
}

static double share_of(const bench_point *p) { return p->composite_share; }

static void limit_section(FILE *f, const bench_config *cfg, const bench_point *pts, int n, const char *const *names)
{
    fprintf(f, "\n## The fetch limit\n\n");
    fprintf(f, "Share of peak = (covered pixels x fetches per pixel / peak rate) / measured ms: the fetch-bound minimum "
               "over the time taken.\n\n");
    fprintf(f, "| material | size | setting | path | composite ms | fetch-bound ms | share of peak | propagate share |\n"
               "|---|---:|---|---|---:|---:|---:|---:|\n");
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; ++i) {
        const bench_point *p = &pts[i];
        if (!usable(p) || p->set.group == BENCH_FAMILY) continue;
        double s = share_of(p);
        if (isfinite(s)) lo = fmin(lo, s), hi = fmax(hi, s);
        if (!p->set.is_own && p->set.group != BENCH_KNOB) continue;
        char st[96];
        setting_text(&p->set, st, sizeof st);
        char prop[16] = "-";
        if (isfinite(p->propagate_share) && p->propagate_share > 0) snprintf(prop, sizeof prop, "%.0f%%", 100 * p->propagate_share);
        fprintf(f, "| %s | %d | %s | %s | %.2f | %.2f | %.0f%% | %s |\n", names[p->set.material], p->set.size, st,
                p->set.path == NACRE_PATH_COMPUTE ? "compute" : "fragment", p->composite_ms, p->composite_fetch_min_ms,
                100 * s, prop);
    }
    fprintf(f, "\nOver every sample-material point the composite ran at %.0f%% to %.0f%% of the peak fetch rate.\n",
            100 * lo, 100 * hi);
    /* The target is judged at 512x512, where per-draw costs weigh less than at the main size;
     * timings need no reference, so points whose reference was skipped count. */
    for (int si = 0; si < cfg->size_count; ++si) {
        int size = cfg->sizes[si];
        double slo = INFINITY, shi = -INFINITY;
        for (int i = 0; i < n; ++i) {
            const bench_point *p = &pts[i];
            if (!p->ok || p->set.group == BENCH_FAMILY || p->set.size != size || !isfinite(share_of(p))) continue;
            slo = fmin(slo, share_of(p)), shi = fmax(shi, share_of(p));
        }
        if (!isfinite(slo)) continue;
        fprintf(f, "- %dx%d: %.0f%% to %.0f%%%s", size, size, 100 * slo, 100 * shi,
                size == 512 ? " (target >= 50% at 512x512): " : ".\n");
        if (size == 512) fprintf(f, "%s.\n", met(slo >= 0.5));
    }
    /* A light change: the propagation's time over its fetch floor, both summed over the layers,
     * so the ratio is the mean per layer. Raster and dilation are once per change, not per layer. */
    double plo = INFINITY, phi = -INFINITY;
    for (int i = 0; i < n; ++i) {
        const bench_point *p = &pts[i];
        if (!p->ok || p->set.group == BENCH_FAMILY || !(p->propagate_fetch_min_ms > 0) || !(p->propagate_ms > 0)) continue;
        double r = p->propagate_ms / p->propagate_fetch_min_ms;
        if (isfinite(r)) plo = fmin(plo, r), phi = fmax(phi, r);
    }
    if (isfinite(plo))
        fprintf(f, "\nA light change: the propagation passes ran at %.2fx to %.2fx their fetch floor per layer over every "
                   "sample-material point with light maps (target <= 2x): %s.\n",
                plo, phi, met(phi <= 2.0));
}

static const bench_point *family_point(const bench_point *pts, int n, int layers, int size, nacre_shading_path path)
{
    for (int i = 0; i < n; ++i)
        if (pts[i].set.group == BENCH_FAMILY && pts[i].set.family_layers == layers && pts[i].set.size == size &&
            pts[i].set.path == path && pts[i].ok)
            return &pts[i];
    return NULL;
}

static void family_section(FILE *f, const bench_config *cfg, const bench_point *pts, int n)
{
    static const int L[] = {1, 2, 4, 8, 16, 32, 64};
    fprintf(f, "\n## Layer count (generated family, light-map mode, 12 taps, 256 light maps)\n\n");
    fprintf(f, "Per added layer = (composite ms at L - at the previous L) / (layers added); its fetch-bound minimum "
               "likewise from the fetch model; ratio = measured / minimum (target <= 1.5 from 2 to 64 layers). "
               "Light change per added layer = the propagation's ms likewise, against its fetch floor (target <= 2).\n\n");
    for (int path = NACRE_PATH_FRAGMENT; path <= NACRE_PATH_COMPUTE; ++path)
        for (int si = 0; si < cfg->size_count; ++si) {
            int size = cfg->sizes[si];
            if (!family_point(pts, n, 1, size, (nacre_shading_path)path)) continue;
            fprintf(f, "\n### %s path, %dx%d\n\n", path == NACRE_PATH_COMPUTE ? "compute" : "fragment", size, size);
            fprintf(f, "| layers | frame ms | composite ms | light moving ms | PSNR dB | per added layer ms | "
                       "fetch-bound ms | ratio | light change per added layer ms | its floor ms | ratio |\n"
                       "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
            double rmin = INFINITY, rmax = -INFINITY, lmin = INFINITY, lmax = -INFINITY;
            const bench_point *prev = NULL;
            for (int li = 0; li < 7; ++li) {
                const bench_point *p = family_point(pts, n, L[li], size, (nacre_shading_path)path);
                if (!p) continue;
                fprintf(f, "| %d | %.2f | %.2f | %.2f | %.2f |", L[li], p->frame_ms, p->composite_ms, p->moving_frame_ms,
                        p->psnr_db);
                if (prev) {
                    double dl = p->layers - prev->layers;
                    double per = (p->composite_ms - prev->composite_ms) / dl;
                    double minimum = (p->composite_fetch_min_ms - prev->composite_fetch_min_ms) / dl;
                    double ratio = per / minimum;
                    double lper = (p->propagate_ms - prev->propagate_ms) / dl;
                    double lfloor = (p->propagate_fetch_min_ms - prev->propagate_fetch_min_ms) / dl;
                    double lratio = lper / lfloor;
                    fprintf(f, " %.3f | %.3f | %.2f | %.3f | %.3f | %.2f |\n", per, minimum, ratio, lper, lfloor, lratio);
                    if (isfinite(ratio)) rmin = fmin(rmin, ratio), rmax = fmax(rmax, ratio);
                    if (isfinite(lratio)) lmin = fmin(lmin, lratio), lmax = fmax(lmax, lratio);
                } else {
                    fprintf(f, " | | | | | |\n");
                }
                prev = p;
            }
            if (isfinite(rmin))
                fprintf(f, "\nEach added layer costs %.2fx to %.2fx its fetch-bound minimum (target <= 1.5x): %s.\n",
                        rmin, rmax, met(rmax <= 1.5));
            if (isfinite(lmin))
                fprintf(f, "A light change costs %.2fx to %.2fx its fetch floor per added layer (target <= 2x): %s.\n",
                        lmin, lmax, met(lmax <= 2.0));
        }
}

static void guide_section(FILE *f, const bench_config *cfg, const bench_point *pts, int n)
{
    static const int L[] = {1, 2, 4, 8, 16, 32, 64};
    fprintf(f, "\n## Guide: milliseconds per frame by layer count and resolution\n\n"
               "Generated family; fixed light (light maps reused) / light moving every frame.\n");
    for (int path = NACRE_PATH_FRAGMENT; path <= NACRE_PATH_COMPUTE; ++path) {
        fprintf(f, "\n%s path%s:\n\n| layers |", path == NACRE_PATH_COMPUTE ? "Compute" : "Fragment",
                (nacre_shading_path)path == cfg->auto_path ? " (the device's automatic choice)" : "");
        for (int si = 0; si < cfg->size_count; ++si) fprintf(f, " %dx%d |", cfg->sizes[si], cfg->sizes[si]);
        fprintf(f, "\n|---:|");
        for (int si = 0; si < cfg->size_count; ++si) fprintf(f, "---:|");
        fprintf(f, "\n");
        for (int li = 0; li < 7; ++li) {
            fprintf(f, "| %d |", L[li]);
            for (int si = 0; si < cfg->size_count; ++si) {
                const bench_point *p = family_point(pts, n, L[li], cfg->sizes[si], (nacre_shading_path)path);
                if (p) fprintf(f, " %.1f / %.1f |", p->frame_ms, p->moving_frame_ms);
                else fprintf(f, " - |");
            }
            fprintf(f, "\n");
        }
    }
}

void bench_write_summary(FILE *f, const bench_config *cfg, const nacre_peak_result *peak, const bench_point *pts, int n,
                         const bench_run_info *run)
{
    if (run->merged_shards)
        fprintf(f, "# nacre bench summary\n\nRe-analysed from bench.csv (nothing measured again): %d points, merged "
                   "from %d shards run on %s.\n", n, run->merged_shards, run->device);
    else if (run->from_csv)
        fprintf(f, "# nacre bench summary\n\nRe-analysed from bench.csv (nothing measured again): %d points.\n", n);
    else
        fprintf(f, "# nacre bench summary\n\nDevice: %s. Reference: %s. %s sweep, %d points, %d timed frames each "
                   "(median), %d warm-up, %d with the light moving. Run took %.1f min; load average before: %s, "
                   "after: %s.\n",
                run->device, bench_reference_kind(), cfg->quick ? "Quick" : "Full", n, cfg->frames, cfg->warmup,
                cfg->moving_frames, run->wall_s / 60, run->load_before, run->load_after);
    fprintf(f, "\n## Peak bilinear fetch rate\n\n%s Shares are quoted against the best pattern of each stage and "
               "format.\n\n| pattern | stage | format | G fetches/s |%s\n|---|---|---|---:|%s\n",
            run->have_after ? "Measured before and after the sweep; the shares use the higher of the two."
                            : "Measured before the sweep.",
            run->have_after ? " before | after |" : "", run->have_after ? "---:|---:|" : "");
    for (int pt = 0; pt < NACRE_PEAK_PATTERN_COUNT; ++pt)
        for (int s = 0; s < NACRE_PEAK_STAGE_COUNT; ++s)
            for (int t = 0; t < NACRE_PEAK_FORMAT_COUNT; ++t) {
                const double rate = peak->rate[pt][s][t].fetches_per_s;
                if (!(rate > 0)) continue; /* a file written before the plain pattern has no such rows */
                fprintf(f, "| %s | %s | %s | %.3f |", nacre_peak_pattern_name((nacre_peak_pattern)pt),
                        nacre_peak_stage_name((nacre_peak_stage)s), nacre_peak_format_name((nacre_peak_format)t),
                        rate * 1e-9);
                if (run->have_after)
                    fprintf(f, " %.3f | %.3f |", run->peak_before.rate[pt][s][t].fetches_per_s * 1e-9,
                            run->peak_after.rate[pt][s][t].fetches_per_s * 1e-9);
                fprintf(f, "\n");
            }
    const char *names[BENCH_MAX_MATERIALS] = {0};
    for (int i = 0; i < n; ++i)
        if (pts[i].set.material >= 0 && pts[i].set.material < BENCH_MAX_MATERIALS) names[pts[i].set.material] = pts[i].material;
    for (int mi = 0; mi < cfg->material_count; ++mi)
        if (!names[mi]) names[mi] = "?";
    if (cfg->grid)
        for (int si = 0; si < cfg->size_count; ++si) {
            candidate rec[2];
            memset(rec, 0, sizeof rec);
            materials_section(f, cfg, pts, n, names, cfg->sizes[si], rec);
            targets_quality(f, cfg, pts, n, names, cfg->sizes[si], rec);
            physics_section(f, cfg, pts, n, names, cfg->sizes[si]);
        }
    if (cfg->grid) limit_section(f, cfg, pts, n, names);
    if (cfg->family) {
        family_section(f, cfg, pts, n);
        guide_section(f, cfg, pts, n);
    }
    if (run->ref_count)
        fprintf(f, "\n## References\n\n| material | size | light map | seconds | |\n|---|---:|---:|---:|---|\n");
    for (int i = 0; i < run->ref_count; ++i) {
        const bench_ref_record *r = &run->refs[i];
        if (r->info.skipped && !isfinite(r->info.seconds))
            fprintf(f, "| %s | %d | %d | - | skipped: a smaller size was over the budget |\n", r->name, r->size,
                    r->info.lightmap_size);
        else
            fprintf(f, "| %s | %d | %d | %.1f | %s |\n", r->name, r->size, r->info.lightmap_size, r->info.seconds,
                    r->info.cached ? "cached" : r->info.skipped ? "skipped: projected over the budget" : "rendered");
    }
    if (run->phys_count)
        fprintf(f, "\n## Physical references (Cycles)\n\nConverged when a doubling of the samples changes the image by "
                   "less than %g RMS; at most %d samples%s.\n\n| material | size | samples | last change | seconds | |\n"
                   "|---|---:|---:|---:|---:|---|\n",
                cfg->phys_tolerance, cfg->phys_max_samples,
                phys_medium_on(&cfg->phys_medium) ? "; a medium between the sheets" : "; vacuum between the sheets");
    for (int i = 0; i < run->phys_count; ++i) {
        const bench_phys_record *r = &run->phys[i];
        fprintf(f, "| %s | %d | %d | %.3g | %.1f | %s%s |\n", r->name, r->size, r->info.samples, r->info.change,
                r->info.seconds, r->info.cached ? "cached" : "rendered",
                r->info.change < cfg->phys_tolerance ? "" : ", not converged");
    }
    int updates = 0, lm_points = 0;
    for (int i = 0; i < n; ++i)
        if (pts[i].ok && pts[i].set.lighting == NACRE_LIGHTING_LIGHTMAP) updates += pts[i].steady_lm_updates, lm_points++;
    fprintf(f, "\n## Fixed light, moving camera\n\nOver the timed frames of %d light-map points (camera moving every "
               "frame, light fixed) the light maps were recomputed %d times (target 0): %s.\n",
            lm_points, updates, met(updates == 0));
    int failed = 0;
    for (int i = 0; i < n; ++i) failed += !pts[i].ok;
    if (failed) fprintf(f, "\n%d point(s) failed; see the note column of bench.csv.\n", failed);
}
