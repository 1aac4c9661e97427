/* The viewer's frame trace (trace.h): per-frame phase times, summarised on exit. */
#include "trace.h"

#include <stdlib.h>
#include <string.h>

static const char *const PHASES[VIEW_PHASE_COUNT] = {"create", "set-material", "render", "present"};

void view_trace_add(view_trace *t, view_phase p, double ms)
{
    if (t->on) t->now.phase_ms[p] += (float)ms;
}

void view_trace_end_frame(view_trace *t, double ms)
{
    if (!t->on) return;
    t->now.ms = (float)ms;
    if (t->count == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 256;
        view_trace_frame *n = realloc(t->frames, cap * sizeof *n);
        if (!n) return; /* the trace stops growing; the viewer goes on */
        t->frames = n, t->cap = cap;
    }
    t->frames[t->count++] = t->now;
    memset(&t->now, 0, sizeof t->now);
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

void view_trace_stats(const float *ms, size_t n, double budget, double *median, double *max, size_t *over)
{
    *median = *max = 0, *over = 0;
    if (n == 0) return;
    float *s = malloc(n * sizeof *s);
    if (!s) return;
    memcpy(s, ms, n * sizeof *s);
    qsort(s, n, sizeof *s, cmp_float);
    *median = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    *max = s[n - 1];
    for (size_t i = 0; i < n; ++i) *over += s[i] > budget;
    free(s);
}

static void frame_line(FILE *out, size_t i, const view_trace_frame *f)
{
    fprintf(out, "view: trace: frame %zu: %.0f ms:", i, f->ms);
    double rest = f->ms;
    for (int p = 0; p < VIEW_PHASE_COUNT; ++p)
        if (f->phase_ms[p] >= 0.5f) fprintf(out, " %s %.0f", PHASES[p], f->phase_ms[p]), rest -= f->phase_ms[p];
    fprintf(out, ", other %.0f", rest > 0 ? rest : 0);
    if (f->scale > 0 && f->scale < 1) fprintf(out, ", at scale %.3g", f->scale);
    if (f->row_count) fprintf(out, ", rows %u+%u", f->row_first, f->row_count);
    if (f->passes[0]) fprintf(out, " (GPU %.0f ms: %s)", f->gpu_ms, f->passes);
    fputc('\n', out);
}

void view_trace_report(const view_trace *t, FILE *out)
{
    if (!t->on) return;
    float *ms = malloc((t->count ? t->count : 1) * sizeof *ms);
    if (!ms) return;
    for (size_t i = 0; i < t->count; ++i) ms[i] = t->frames[i].ms;
    double median, max;
    size_t over, longest = 0;
    view_trace_stats(ms, t->count, VIEW_TRACE_BUDGET_MS, &median, &max, &over);
    for (size_t i = 0; i < t->count; ++i)
        if (ms[i] > ms[longest]) longest = i;
    fprintf(out, "view: trace: startup %.0f ms (window, context, swapchain, UI) before frame 0\n", t->startup_ms);
    fprintf(out, "view: trace: %zu frames, median %.1f ms, longest %.0f ms (frame %zu), %zu over %.0f ms\n", t->count,
            median, max, longest, over, VIEW_TRACE_BUDGET_MS);
    /* The frames while interacting alone (a drag): what the adaptive render scale is for. */
    size_t n = 0;
    float lo = 1, hi = 0;
    for (size_t i = 0; i < t->count; ++i)
        if (t->frames[i].interacting) {
            ms[n++] = t->frames[i].ms;
            float sc = t->frames[i].scale > 0 ? t->frames[i].scale : 1;
            lo = sc < lo ? sc : lo, hi = sc > hi ? sc : hi;
        }
    if (n) {
        view_trace_stats(ms, n, VIEW_TRACE_BUDGET_MS, &median, &max, &over);
        fprintf(out, "view: trace: while interacting: %zu frames, median %.1f ms, longest %.0f ms, %zu over %.0f ms; scale %.3g to %.3g\n",
                n, median, max, over, VIEW_TRACE_BUDGET_MS, lo, hi);
    }
    for (size_t i = 0; i < t->count; ++i)
        if (t->frames[i].ms > VIEW_TRACE_BUDGET_MS || i == longest) frame_line(out, i, &t->frames[i]);
    free(ms);
}

void view_trace_free(view_trace *t)
{
    free(t->frames);
    memset(t, 0, sizeof *t);
}
