/* nacre fit (docs/physics.md, "Fitting"): the material parameters with no physical counterpart,
 * searched to match the physical reference. free.c maps a parameter vector to a material;
 * simplex.c minimizes over it; eval.c is the error it minimizes, over pairs of a view and a
 * light; tools/cli/cli_fit.c is the command (its options, the pairs, the report). */
#ifndef NACRE_FIT_H
#define NACRE_FIT_H

#include <stdbool.h>
#include <stddef.h>

#include "nacre/nacre.h"
#include "phys/phys.h"

#define FIT_MAX_PARAMS 16

/* What may be fitted. Each is a multiplier on the starting material's value, searched in log
 * space (so it stays positive and a step is a ratio), except the tint's absorption. */
enum {
    FIT_BLUR_PER_DEPTH = 1u << 0,     /* blur_per_depth, one factor for r, g and b (their ratio kept) */
    FIT_BLUR_PER_DEPTH_RGB = 1u << 1, /* blur_per_depth, a factor per channel */
    FIT_VIEW_FALLOFF = 1u << 2,       /* view_falloff (0 in the file: from the total depth) */
    FIT_BLUR = 1u << 3,               /* every layer's blur, one factor (their ratios kept) */
    FIT_TINT = 1u << 4,               /* an absorption per channel: tint_k *= exp(-a^2 d_(k+1) / D) */
    /* The layers between the outer and the deepest, all alike (a medium's slices): their opacity
     * and their constant colour per channel, each searched as a logit so it stays in (0, 1). */
    FIT_INNER_OPACITY = 1u << 5,
    FIT_INNER_BASE = 1u << 6,
    /* Layer 0's tint alone, tint_0 *= exp(-a^2) per channel: the first gap's own absorption, when
     * it stands for a medium of its own (epidermis over dermis). */
    FIT_OUTER_TINT = 1u << 7
};

typedef struct fit_space {
    unsigned kinds;
    int n;                       /* parameters */
    const nacre_material *start; /* not owned */
    double bpd[3], falloff_m, depth_m;
} fit_space;

/* Parses a comma-separated list of the names above ("blur_per_depth", "blur_per_depth.rgb",
 * "view_falloff", "blur", "tint", "inner_opacity", "inner_base", "tint.outer"). false with a message naming
 * the bad entry, or why the material cannot have it fitted. */
bool fit_space_init(fit_space *s, const nacre_material *start, const char *list, char *msg, size_t len);
/* The material at parameter vector x (0 is the start): `out` must be a copy of the start. */
void fit_space_apply(const fit_space *s, const double *x, nacre_material *out);
/* "blur_per_depth 1.2, view_falloff 3 mm" for the fitted values of m. */
void fit_space_describe(const fit_space *s, const nacre_material *m, char *buf, size_t len);

/* Nelder-Mead over n <= FIT_MAX_PARAMS parameters from x (the result is written back), the
 * first simplex `step` away along each axis, at most max_evals evaluations of f; stops early when
 * the simplex's values agree within rel_tol (relative). f returns NAN for a failed evaluation,
 * which stops the search. Returns the best value; *evals gets the count. */
typedef double (*fit_objective)(void *user, const double *x);
double fit_simplex(fit_objective f, void *user, int n, double *x, double step, int max_evals, double rel_tol,
                   int *evals);

/* One view and light, its reference and its frame. */
typedef struct fit_pair {
    nacre_frame_desc frame;
    char name[96];
    phys_result ref;
    double before, after; /* RMS error at the start and at the fit */
    /* The same less the reference's own noise (phys_noise_ms, in quadrature): what the error
     * against the converged reference would be. */
    double before_clean, after_clean;
} fit_pair;

/* What the search evaluates (eval.c): the renderer drawing m, pairs [0, fitted) fitted and
 * [fitted, total) held out; err holds why an evaluation failed. */
typedef struct fit_problem {
    nacre_renderer *r;
    nacre_material *m; /* the material under evaluation: the start's copy, parameters applied */
    fit_space space;
    fit_pair *pairs;
    int fitted, total;
    double best; /* the lowest RMS error so far (start at INFINITY): each new one is printed */
    nacre_error err;
} fit_problem;

/* Mean square difference over RGB of the pixels either image covers; NAN for other sizes. With
 * ref_share, also the fraction of those pixels that b (the reference) covers, over which its
 * noise is spread. */
double fit_mse(const nacre_image *a, const nacre_image *b, double *ref_share);
/* fit_simplex's objective (user: the fit_problem): the RMS error over the fitted pairs at x; NAN
 * (err set) when a render fails. */
double fit_objective_rms(void *user, const double *x);
/* The RMS error of pairs [from, to) at x, each pair's kept in its before or after (and, less the
 * references' noise, before_clean or after_clean; *clean, when given, their RMS). */
double fit_measure(fit_problem *p, const double *x, int from, int to, bool after, double *clean);
/* Every pair's physical reference of m0 on mesh (from the cache or Blender), with progress on
 * stderr; false (err set) when one fails. */
bool fit_references(fit_problem *p, const nacre_material *m0, const nacre_mesh *mesh, const phys_settings *set,
                    const phys_run *run);

#endif
