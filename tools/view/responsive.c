/* The viewer's responsiveness helpers (responsive.h). */
#include "responsive.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

const char *view_cache_dir(const char *opt, char *buf, size_t len)
{
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    int n = -1;
    if (opt) n = snprintf(buf, len, "%s", opt);
    else if (xdg && *xdg) n = snprintf(buf, len, "%s/nacre", xdg);
    else if (home && *home) n = snprintf(buf, len, "%s/.cache/nacre", home);
    return n > 0 && (size_t)n < len ? buf : NULL;
}

void view_scale_note(view_scale *s, float ms, float scale)
{
    if (!(ms >= 0) || !(scale > 0)) return;
    s->ms[s->i] = ms, s->scale[s->i] = scale;
    s->i = (s->i + 1) % VIEW_SCALE_HISTORY;
    if (s->count < VIEW_SCALE_HISTORY) s->count++;
}

float view_scale_next(view_scale *s, bool interacting, float budget_ms)
{
    float full = 0; /* the estimate of a frame at scale 1 */
    for (int k = 0; k < s->count; ++k) {
        float e = s->ms[k] / (s->scale[k] * s->scale[k]);
        if (e > full) full = e;
    }
    float want = 1;
    if (interacting && full > budget_ms && budget_ms > 0) {
        want = floorf(sqrtf(budget_ms / full) / VIEW_SCALE_STEP) * VIEW_SCALE_STEP;
        if (want < VIEW_SCALE_MIN) want = VIEW_SCALE_MIN;
    }
    s->current = want;
    return want;
}
