/* The sweep's progress bar: one line on stderr, redrawn in place, only when stderr is a
 * terminal (a log or a CI run gets no control characters). The estimate of the time left
 * weighs the points by their expected cost. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "bench.h"

void bench_progress_init(bench_progress *p, int total, double weight_total)
{
    memset(p, 0, sizeof *p);
    p->tty = isatty(STDERR_FILENO);
    p->total = total;
    p->weight_total = weight_total > 0 ? weight_total : 1;
    p->start_s = bench_now_s();
}

static void clock_text(char *buf, size_t len, double s)
{
    if (!isfinite(s) || s < 0) snprintf(buf, len, "--:--");
    else if (s >= 3600) snprintf(buf, len, "%d:%02d:%02d", (int)s / 3600, (int)s / 60 % 60, (int)s % 60);
    else snprintf(buf, len, "%d:%02d", (int)s / 60, (int)s % 60);
}

void bench_progress_show(bench_progress *p, const char *label, double sub_fraction, double next_weight)
{
    if (!p->tty) return;
    if (label) snprintf(p->label, sizeof p->label, "%s", label);
    double done_w = p->weight_done + (sub_fraction > 0 ? sub_fraction * next_weight : 0);
    double frac = done_w / p->weight_total;
    if (frac > 1) frac = 1;
    double elapsed = bench_now_s() - p->start_s;
    double left = frac > 0.002 ? elapsed * (1 - frac) / frac : NAN;
    char e[16], l[16], bar[31];
    clock_text(e, sizeof e, elapsed);
    clock_text(l, sizeof l, left);
    int fill = (int)(frac * 30 + 0.5);
    for (int i = 0; i < 30; ++i) bar[i] = i < fill ? '#' : '.';
    bar[30] = '\0';
    fprintf(stderr, "\r\033[K[%s] %d/%d  %s elapsed, ~%s left  %.60s", bar, p->done, p->total, e, l, p->label);
    fflush(stderr);
}

void bench_progress_step(bench_progress *p, double weight)
{
    p->done++;
    p->weight_done += weight;
    bench_progress_show(p, NULL, 0, 0);
}

void bench_progress_end(bench_progress *p)
{
    if (!p->tty) return;
    fprintf(stderr, "\r\033[K");
    fflush(stderr);
}
