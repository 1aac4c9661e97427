/* The fitted parameters of a material (fit.h): names, their vector and back. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fit.h"

static const struct { const char *name; unsigned kind; int n; } NAMES[] = {
    {"blur_per_depth", FIT_BLUR_PER_DEPTH, 1}, {"blur_per_depth.rgb", FIT_BLUR_PER_DEPTH_RGB, 3},
    {"view_falloff", FIT_VIEW_FALLOFF, 1},     {"blur", FIT_BLUR, 1},
    {"tint", FIT_TINT, 3},
    {"inner_opacity", FIT_INNER_OPACITY, 1},
    {"inner_base", FIT_INNER_BASE, 3},
    {"tint.outer", FIT_OUTER_TINT, 3},
};
#define NAME_COUNT ((int)(sizeof NAMES / sizeof NAMES[0]))

/* The file format's bounds (docs/materials.md): blur_per_depth and blur up to 1000. */
static double clampd(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

/* A value in [0, 1] moved by x in logit space from its start (kept off 0 and 1 so it can move);
 * x = 0 is the start as it was, so the fit's "before" is the file. */
static float logit_move(double start, double x)
{
    if (x == 0) return (float)start;
    double p = clampd(start, 1e-3, 1 - 1e-3);
    return (float)(1.0 / (1.0 + exp(-(log(p / (1 - p)) + x))));
}

bool fit_space_init(fit_space *s, const nacre_material *start, const char *list, char *msg, size_t len)
{
    memset(s, 0, sizeof *s);
    s->start = start;
    const char *p = list && *list ? list : NULL;
    while (p) {
        const char *end = strchr(p, ',');
        size_t n = end ? (size_t)(end - p) : strlen(p);
        if (n == 0) {
            snprintf(msg, len, "--free: an empty entry in \"%s\"", list);
            return false;
        }
        int i = 0;
        while (i < NAME_COUNT && !(strlen(NAMES[i].name) == n && !strncmp(NAMES[i].name, p, n))) ++i;
        if (i == NAME_COUNT) {
            snprintf(msg, len, "--free: \"%.*s\" is not a fitted parameter (blur_per_depth, blur_per_depth.rgb, "
                     "view_falloff, blur, tint, inner_opacity, inner_base, tint.outer)", (int)n, p);
            return false;
        }
        if (s->kinds & NAMES[i].kind) {
            snprintf(msg, len, "--free: \"%s\" is given twice", NAMES[i].name);
            return false;
        }
        s->kinds |= NAMES[i].kind, s->n += NAMES[i].n;
        p = end ? end + 1 : NULL;
    }
    if ((s->kinds & FIT_BLUR_PER_DEPTH) && (s->kinds & FIT_BLUR_PER_DEPTH_RGB)) {
        snprintf(msg, len, "--free: blur_per_depth and blur_per_depth.rgb are the same parameter; give one");
        return false;
    }
    if (s->n == 0) {
        snprintf(msg, len, "--free: nothing to fit");
        return false;
    }
    if (start->layer_count < 2) {
        snprintf(msg, len, "a one-layer material has no depth: nothing of it can be fitted");
        return false;
    }
    if ((s->kinds & (FIT_INNER_OPACITY | FIT_INNER_BASE)) && start->layer_count < 3) {
        snprintf(msg, len, "--free: inner_opacity and inner_base fit the layers between the outer and the deepest; "
                 "this material has none");
        return false;
    }
    for (int k = 1; (s->kinds & FIT_INNER_BASE) && k + 1 < start->layer_count; ++k) {
        if (start->layers[k].base_source != NACRE_SOURCE_CONSTANT) {
            snprintf(msg, len, "--free: inner_base fits constant colours; layer %d's base is a map", k);
            return false;
        }
    }
    s->depth_m = nacre_material_total_depth(start);
    /* A zero start has no ratio to keep: start the search from the format's default of 1. */
    for (int c = 0; c < 3; ++c) s->bpd[c] = start->blur_per_depth[c] > 0 ? start->blur_per_depth[c] : 1.0;
    s->falloff_m = start->view_falloff_m > 0 ? start->view_falloff_m : fmax(s->depth_m, 1e-6);
    return true;
}

void fit_space_apply(const fit_space *s, const double *x, nacre_material *m)
{
    int i = 0;
    if (s->kinds & FIT_BLUR_PER_DEPTH_RGB) {
        for (int c = 0; c < 3; ++c) m->blur_per_depth[c] = (float)clampd(s->bpd[c] * exp(x[i++]), 0, 1000);
    } else if (s->kinds & FIT_BLUR_PER_DEPTH) {
        for (int c = 0; c < 3; ++c) m->blur_per_depth[c] = (float)clampd(s->bpd[c] * exp(x[i]), 0, 1000);
        ++i;
    }
    if (s->kinds & FIT_VIEW_FALLOFF) {
        /* The file's range: up to 1e6 of its units. */
        m->view_falloff_m = (float)clampd(s->falloff_m * exp(x[i++]), 1e-9, 1e6 * m->unit_m);
    }
    if (s->kinds & FIT_BLUR) {
        double f = exp(x[i++]);
        for (int k = 0; k < m->layer_count; ++k)
            for (int c = 0; c < 3; ++c)
                m->layers[k].blur[c] = (float)clampd(s->start->layers[k].blur[c] * f, 0, 1000);
    }
    if (s->kinds & FIT_TINT) {
        /* Layer k's tint colours the light on its way through the gap below it: exp(-a^2 d_(k+1) / D)
         * spreads an absorption over the depth like a medium's, never above the start's tint
         * (tints are at most 1) whatever the sign the search takes. */
        for (int c = 0; c < 3; ++c, ++i)
            for (int k = 0; k + 1 < m->layer_count; ++k)
                m->layers[k].tint[c] =
                    (float)(s->start->layers[k].tint[c] * exp(-x[i] * x[i] * m->layers[k + 1].depth_m / s->depth_m));
    }
    if (s->kinds & FIT_INNER_OPACITY) {
        for (int k = 1; k + 1 < m->layer_count; ++k) m->layers[k].opacity = logit_move(s->start->layers[1].opacity, x[i]);
        ++i;
    }
    if (s->kinds & FIT_INNER_BASE) {
        for (int c = 0; c < 3; ++c, ++i)
            for (int k = 1; k + 1 < m->layer_count; ++k)
                m->layers[k].base_color[c] = logit_move(s->start->layers[1].base_color[c], x[i]);
    }
    if (s->kinds & FIT_OUTER_TINT) {
        /* On top of what FIT_TINT gave layer 0 (never above it, as there). */
        for (int c = 0; c < 3; ++c, ++i) m->layers[0].tint[c] *= (float)exp(-x[i] * x[i]);
    }
}

void fit_space_describe(const fit_space *s, const nacre_material *m, char *buf, size_t len)
{
    size_t o = 0;
    buf[0] = '\0';
#define ADD(...) (o += (size_t)snprintf(buf + o, o < len ? len - o : 0, __VA_ARGS__))
    const double unit = m->unit_m > 0 ? m->unit_m : 1.0;
    const char *u = m->units ? m->units : "m";
    if (s->kinds & (FIT_BLUR_PER_DEPTH | FIT_BLUR_PER_DEPTH_RGB)) {
        const float *b = m->blur_per_depth;
        if (b[0] == b[1] && b[1] == b[2]) ADD("blur_per_depth %.4g", b[0]);
        else ADD("blur_per_depth [%.4g, %.4g, %.4g]", b[0], b[1], b[2]);
    }
    if (s->kinds & FIT_VIEW_FALLOFF) {
        if (m->view_falloff_m > 0) ADD("%sview_falloff %.4g %s", o ? ", " : "", m->view_falloff_m / unit, u);
        else ADD("%sview_falloff 0 (the total depth, %.4g %s)", o ? ", " : "", s->depth_m / unit, u);
    }
    if (s->kinds & FIT_BLUR) {
        ADD("%sblur", o ? ", " : "");
        for (int k = 1; k < m->layer_count; ++k) ADD(" %.4g", m->layers[k].blur[0]);
    }
    if (s->kinds & FIT_TINT) {
        double t[3] = {1, 1, 1};
        for (int k = 0; k + 1 < m->layer_count; ++k)
            for (int c = 0; c < 3; ++c) t[c] *= m->layers[k].tint[c];
        ADD("%stints' product (linear) [%.4g, %.4g, %.4g]", o ? ", " : "", t[0], t[1], t[2]);
    }
    if (s->kinds & FIT_INNER_OPACITY) ADD("%sinner opacity %.4g", o ? ", " : "", m->layers[1].opacity);
    if (s->kinds & FIT_INNER_BASE) {
        const float *b = m->layers[1].base_color;
        ADD("%sinner base (linear) [%.4g, %.4g, %.4g]", o ? ", " : "", b[0], b[1], b[2]);
    }
    if (s->kinds & FIT_OUTER_TINT) {
        const float *t = m->layers[0].tint;
        ADD("%souter tint (linear) [%.4g, %.4g, %.4g]", o ? ", " : "", t[0], t[1], t[2]);
    }
#undef ADD
}
