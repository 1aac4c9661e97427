/* eval.c - nacre fit's error (fit.h): the renderer's image of each pair against its physical
 * reference, for a parameter vector; the progress of the search on stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fit.h"
#include "nacre/util.h"

double fit_mse(const nacre_image *a, const nacre_image *b, double *ref_share)
{
    if (a->width != b->width || a->height != b->height) return NAN;
    double se = 0;
    long n = 0, in_ref = 0;
    for (size_t i = 0; i < (size_t)a->width * a->height; ++i) {
        const float *p = a->rgba + 4 * i, *q = b->rgba + 4 * i;
        if (!(p[3] > 0 || q[3] > 0)) continue;
        for (int c = 0; c < 3; ++c) {
            double d = isfinite(p[c]) && isfinite(q[c]) ? (double)p[c] - q[c] : 1e3;
            se += d * d;
        }
        n += 3;
        in_ref += q[3] > 0 ? 3 : 0;
    }
    if (ref_share) *ref_share = n ? (double)in_ref / (double)n : 0;
    return n ? se / (double)n : NAN;
}

/* The mean square error of pair i with the material as it is; NAN (err set) on a failed render.
 * *clean: the same less the reference's noise (at least 0). */
static double pair_error(fit_problem *st, int i, double *clean)
{
    nacre_image img;
    if (nacre_renderer_render(st->r, &st->pairs[i].frame, &st->err) != NACRE_OK ||
        nacre_renderer_read_image(st->r, &img, &st->err) != NACRE_OK) {
        return NAN;
    }
    double share = 0, e = fit_mse(&img, &st->pairs[i].ref.image, &share);
    nacre_image_free(&img);
    if (clean) *clean = fmax(e - share * phys_noise_ms(&st->pairs[i].ref), 0.0);
    return e;
}

static bool set_params(fit_problem *st, const double *x)
{
    fit_space_apply(&st->space, x, st->m);
    return nacre_renderer_set_material(st->r, 0, st->m, &st->err) == NACRE_OK;
}

double fit_objective_rms(void *user, const double *x)
{
    fit_problem *st = user;
    if (!set_params(st, x)) return NAN;
    double sum = 0;
    for (int i = 0; i < st->fitted; ++i) sum += pair_error(st, i, NULL);
    double e = sqrt(sum / st->fitted);
    if (e < st->best) {
        char desc[256];
        fit_space_describe(&st->space, st->m, desc, sizeof desc);
        fprintf(stderr, "fit: RMS error %.5f: %s\n", e, desc);
        st->best = e;
    }
    return e;
}

double fit_measure(fit_problem *st, const double *x, int from, int to, bool after, double *clean)
{
    if (!set_params(st, x)) return NAN;
    double sum = 0, sum_clean = 0;
    for (int i = from; i < to; ++i) {
        double c = 0, e = sqrt(pair_error(st, i, &c));
        fit_pair *p = &st->pairs[i];
        *(after ? &p->after : &p->before) = e;
        *(after ? &p->after_clean : &p->before_clean) = sqrt(c);
        sum += e * e, sum_clean += c;
    }
    if (clean) *clean = sqrt(sum_clean / (to - from));
    return sqrt(sum / (to - from));
}

bool fit_references(fit_problem *st, const nacre_material *m0, const nacre_mesh *mesh, const phys_settings *set,
                    const phys_run *run)
{
    double t0 = nacre_now_ms();
    for (int i = 0; i < st->total; ++i) {
        bool cached = false;
        fit_pair *p = &st->pairs[i];
        fprintf(stderr, "fit: reference %d of %d (%s, %s)...\n", i + 1, st->total, p->name,
                i < st->fitted ? "fitted" : "held out");
        if (!phys_reference(m0, mesh, &p->frame, set, run, &p->ref, &cached, NULL, &st->err)) return false;
        if (p->ref.change >= set->tolerance) {
            fprintf(stderr, "nacre: fit: warning: the reference of %s stopped at %d samples before the tolerance\n",
                    p->name, p->ref.samples);
        }
    }
    fprintf(stderr, "fit: %d references in %.1f s\n", st->total, (nacre_now_ms() - t0) * 1e-3);
    return true;
}
