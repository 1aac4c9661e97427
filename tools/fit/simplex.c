/* Nelder-Mead with the standard coefficients (reflect 1, expand 2, contract 1/2, shrink 1/2):
 * no gradients, a few dozen evaluations for a handful of parameters, which suits an objective
 * that is a GPU render and has no derivative to offer. */
#include <math.h>
#include <string.h>

#include "fit.h"

typedef struct vertex { double x[FIT_MAX_PARAMS], f; } vertex;

static void sort(vertex *v, int n)
{
    for (int i = 1; i <= n; ++i)
        for (int j = i; j > 0 && v[j].f < v[j - 1].f; --j) {
            vertex t = v[j];
            v[j] = v[j - 1], v[j - 1] = t;
        }
}

/* x = c + t (c - w) */
static void along(int n, const double *c, const double *w, double t, double *x)
{
    for (int i = 0; i < n; ++i) x[i] = c[i] + t * (c[i] - w[i]);
}

typedef struct search {
    fit_objective f;
    void *user;
    int evals;
    bool failed; /* an evaluation gave NAN */
} search;

static double eval(search *s, vertex *v)
{
    s->evals++;
    v->f = s->f(s->user, v->x);
    if (isnan(v->f)) s->failed = true;
    return v->f;
}

double fit_simplex(fit_objective f, void *user, int n, double *x, double step, int max_evals, double rel_tol,
                   int *evals)
{
    vertex v[FIT_MAX_PARAMS + 1];
    search s = {f, user, 0, false};
    for (int i = 0; i <= n && !s.failed; ++i) {
        memcpy(v[i].x, x, sizeof(double) * (size_t)n);
        if (i > 0) v[i].x[i - 1] += step;
        eval(&s, &v[i]);
    }
    while (!s.failed && s.evals < max_evals) {
        sort(v, n);
        if (fabs(v[n].f - v[0].f) <= rel_tol * fabs(v[0].f) + 1e-30) break;
        double c[FIT_MAX_PARAMS] = {0};
        for (int i = 0; i < n; ++i)
            for (int k = 0; k < n; ++k) c[k] += v[i].x[k] / n;
        vertex r, t;
        along(n, c, v[n].x, 1.0, r.x);
        eval(&s, &r);
        if (s.failed) break;
        if (r.f < v[0].f) {
            along(n, c, v[n].x, 2.0, t.x);
            eval(&s, &t);
            if (!s.failed) v[n] = t.f < r.f ? t : r;
        } else if (r.f < v[n - 1].f) {
            v[n] = r;
        } else {
            /* Contract towards the better of the worst and its reflection. */
            bool outside = r.f < v[n].f;
            along(n, c, v[n].x, outside ? 0.5 : -0.5, t.x);
            eval(&s, &t);
            if (s.failed) break;
            if (t.f < (outside ? r.f : v[n].f)) {
                v[n] = t;
            } else {
                for (int i = 1; i <= n && !s.failed; ++i) {
                    for (int k = 0; k < n; ++k) v[i].x[k] = v[0].x[k] + 0.5 * (v[i].x[k] - v[0].x[k]);
                    eval(&s, &v[i]);
                }
            }
        }
    }
    if (evals) *evals = s.evals;
    if (s.failed) return NAN;
    sort(v, n);
    memcpy(x, v[0].x, sizeof(double) * (size_t)n);
    return v[0].f;
}
